//! A linear pre-scan that bounds how deeply the model text nests before any
//! YAML parser sees it. The parsers' cost grows faster than linearly with
//! depth (100 000 nested `[` took 38 s to reject), while a model file nests
//! about five levels deep; text nesting deeper than [`MAX_NESTING_DEPTH`] is
//! rejected at the line where the limit is passed, after one pass over the
//! bytes.
//!
//! Depth counts open block collections (by indentation, including compact
//! `- - x` and `- a: b` forms and indentless sequences) plus open flow
//! collections (`[`, `{`). Comments, quoted scalars, block scalars (`|`, `>`)
//! and plain scalars with their continuation lines are skipped, so brackets
//! inside text do not count. The count may overestimate the depth (a plain
//! scalar's continuation line that starts with `[` in a flow collection, which
//! the parser rejects anyway), never underestimate it; a test checks this on
//! thousands of generated YAML and JSON documents full of brackets, quotes and
//! comment signs.

use crate::error::ModelError;

/// Deepest nesting of collections accepted in a model file. The model
/// itself needs five (`mounts[0].hydraulic` inside the top-level map, plus a
/// flow array).
pub const MAX_NESTING_DEPTH: usize = 64;

fn is_blank(b: Option<&u8>) -> bool {
    matches!(b, None | Some(b' ' | b'\t' | b'\r'))
}

/// Where the scan stands between lines.
enum Carry {
    /// Ordinary content.
    None,
    /// Inside a quoted scalar opened with this quote byte.
    Quote(u8),
    /// Inside a block scalar owned by a node at column `owner`; `content` is
    /// the indentation of its first non-blank line once seen.
    BlockScalar {
        owner: usize,
        content: Option<usize>,
    },
}

/// Rejects `text` whose collections nest deeper than [`MAX_NESTING_DEPTH`].
pub(crate) fn check_nesting(text: &str) -> Result<(), ModelError> {
    // Open block collections: (column, is a sequence).
    let mut block: Vec<(usize, bool)> = Vec::new();
    let mut flow = 0usize;
    let mut carry = Carry::None;
    // A node may start here (kept across lines inside flow collections).
    let mut node_start = true;
    // Inside a flow collection, just after a quoted scalar (`"a":1` is a key).
    let mut after_quote = false;
    // A block-context plain scalar that lines indented past this column continue.
    let mut plain_parent: Option<usize> = None;
    for (n, line) in text.split('\n').enumerate() {
        let b = line.as_bytes();
        let indent = b.iter().take_while(|&&c| c == b' ').count();
        let blank = b[indent..].iter().all(|c| c.is_ascii_whitespace());
        if let Carry::BlockScalar { owner, content } = carry {
            if blank {
                continue;
            }
            match content {
                None if indent > owner => {
                    carry = Carry::BlockScalar {
                        owner,
                        content: Some(indent),
                    };
                    continue;
                }
                Some(m) if indent >= m => continue,
                _ => carry = Carry::None,
            }
        }
        if let Some(parent) = plain_parent {
            if blank {
                continue;
            }
            if indent > parent {
                // Text of the scalar, up to a comment that ends it.
                if b.windows(2).any(|w| is_blank(Some(&w[0])) && w[1] == b'#') {
                    plain_parent = None;
                }
                continue;
            }
            plain_parent = None;
        }
        let mut i = 0;
        // Column of the node that owns what follows on this line (a block
        // scalar's or a plain scalar's parent), and of the current token.
        let mut key_col = indent;
        let mut tok_col = indent;
        let mut in_plain = false;
        if flow == 0 && matches!(carry, Carry::None) {
            if blank || b[indent] == b'#' {
                continue;
            }
            node_start = true;
            if b.starts_with(b"---") || b.starts_with(b"...") {
                block.clear();
                i = 3;
            } else {
                while block.last().is_some_and(|&(c, _)| c > indent) {
                    block.pop();
                }
                let entry = b[indent] == b'-' && is_blank(b.get(indent + 1));
                if !entry {
                    // A key after an indentless sequence (`k:` then `- x` at
                    // the column of `k`) ends that sequence.
                    while block.len() >= 2
                        && block[block.len() - 1] == (indent, true)
                        && block[block.len() - 2].0 == indent
                    {
                        block.pop();
                    }
                    if block.last().is_none_or(|&(c, _)| c < indent) {
                        block.push((indent, false));
                    }
                }
                i = indent;
            }
        }
        while i < b.len() {
            let c = b[i];
            if let Carry::Quote(q) = carry {
                if q == b'\'' && c == b'\'' {
                    if b.get(i + 1) == Some(&b'\'') {
                        i += 1;
                    } else {
                        carry = Carry::None;
                        node_start = false;
                        after_quote = true;
                    }
                } else if q == b'"' && c == b'\\' {
                    i += 1;
                } else if q == b'"' && c == b'"' {
                    carry = Carry::None;
                    node_start = false;
                    after_quote = true;
                }
                i += 1;
                continue;
            }
            if c == b' ' || c == b'\t' || c == b'\r' {
                i += 1;
                continue;
            }
            if c == b'#' && (i == 0 || is_blank(b.get(i - 1))) {
                in_plain = false;
                break;
            }
            let quoted_before = std::mem::take(&mut after_quote);
            if flow > 0 {
                match c {
                    b'[' | b'{' => {
                        flow += 1;
                        node_start = true;
                    }
                    b']' | b'}' => {
                        flow -= 1;
                        node_start = false;
                    }
                    b',' => node_start = true,
                    b':' if quoted_before || is_blank(b.get(i + 1)) => node_start = true,
                    b'?' if is_blank(b.get(i + 1)) => node_start = true,
                    b'\'' | b'"' if node_start => carry = Carry::Quote(c),
                    _ => node_start = false,
                }
            } else if node_start {
                match c {
                    b'-' | b'?' if is_blank(b.get(i + 1)) => {
                        // A sequence entry right of the enclosing block, or an
                        // indentless sequence as a mapping's value.
                        let seq = c == b'-';
                        match block.last() {
                            Some(&(top, _)) if top > i => {}
                            Some(&(top, is_seq)) if top == i && (is_seq || !seq) => {}
                            _ => block.push((i, seq)),
                        }
                        key_col = i;
                    }
                    b':' if is_blank(b.get(i + 1)) => {}
                    b'[' | b'{' => flow = 1,
                    b'\'' | b'"' => {
                        tok_col = i;
                        carry = Carry::Quote(c);
                    }
                    b'|' | b'>' => {
                        // An indentation indicator (`|2-`) fixes the content's
                        // indentation; else its first non-blank line does.
                        let explicit = b[i + 1..]
                            .iter()
                            .take(2)
                            .find(|c| c.is_ascii_digit())
                            .map(|d| key_col + usize::from(d - b'0'));
                        carry = Carry::BlockScalar {
                            owner: key_col,
                            content: explicit,
                        };
                        break;
                    }
                    b'&' | b'!' => {
                        while i + 1 < b.len() && !is_blank(b.get(i + 1)) {
                            i += 1;
                        }
                    }
                    _ => {
                        tok_col = i;
                        in_plain = true;
                        node_start = false;
                    }
                }
            } else if c == b':' && is_blank(b.get(i + 1)) {
                // The token before was a key: of a mapping that starts here
                // when it stands right of the enclosing block (`- a: 1`).
                key_col = tok_col;
                if block.last().is_none_or(|&(top, _)| top < tok_col) {
                    block.push((tok_col, false));
                }
                in_plain = false;
                node_start = true;
            }
            if block.len() + flow > MAX_NESTING_DEPTH {
                return Err(ModelError {
                    path: String::new(),
                    line: Some(n + 1),
                    column: None,
                    message: format!(
                        "collections nest deeper than the limit of {MAX_NESTING_DEPTH} levels"
                    ),
                });
            }
            i += 1;
        }
        if in_plain && flow == 0 && matches!(carry, Carry::None) {
            plain_parent = Some(key_col);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn depth_ok(text: &str) -> bool {
        check_nesting(text).is_ok()
    }

    #[test]
    fn limit_counts_flow_and_block_levels() {
        let at = |n: usize| format!("a: {}{}\n", "[".repeat(n), "]".repeat(n));
        // The top-level map is one level.
        assert!(depth_ok(&at(MAX_NESTING_DEPTH - 1)));
        assert!(!depth_ok(&at(MAX_NESTING_DEPTH)));
        let seqs = |n: usize| format!("{}x\n", "- ".repeat(n));
        assert!(depth_ok(&seqs(MAX_NESTING_DEPTH)));
        assert!(!depth_ok(&seqs(MAX_NESTING_DEPTH + 1)));
        let e = check_nesting(&format!("a: 1\nb: 2\nc: {}", "{a: ".repeat(100))).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("64"), "{e}");
    }

    #[test]
    fn brackets_in_text_do_not_count() {
        let many = "[".repeat(200);
        for text in [
            format!("a: '{many}'\n"),
            format!("a: \"{many}\\\"\"\n"),
            format!("a: \"x\n  {many}\"\n"),
            format!("a: b # {many}\n"),
            format!("# {many}\n"),
            format!("a: see {many}\n"),
            format!("a: |\n  {many}\n\n  {many}\nb: 1\n"),
            format!("- k: >-\n    {many}\n  j: [1]\n"),
            format!("a: [it's, \"{many}\"]\n"),
            format!("{{\"a\":\"{many}\"}}\n"),
            format!("a: plain\n  continued {many}\n"),
        ] {
            assert!(depth_ok(&text), "{text}");
        }
        // A block scalar ends where its indentation does.
        assert!(!depth_ok(&format!("- k: |\n    x\n  j: {many}\n")));
        // Quotes inside plain scalars open nothing; JSON-style adjacent
        // values and plain continuation lines are followed.
        for text in [
            format!("a: [b:\"x, {many}]\n"),
            format!("{{\"a\":\"]]]]\", \"b\":{many}\n"),
            format!("a: [x\n \"y, {many}\n"),
            format!("a: x\n  \"y\nb: {many}\n"),
        ] {
            assert!(!depth_ok(&text), "{text}");
        }
    }

    /// A document nesting `depth` containers, mixing maps and sequences, with
    /// leaves that are strings full of brackets, quotes and comment signs.
    fn nested(depth: usize, seed: &mut u64) -> serde_yaml::Value {
        use serde_yaml::Value;
        fn next(seed: &mut u64) -> usize {
            *seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (*seed >> 33) as usize
        }
        fn leaf(seed: &mut u64) -> Value {
            let nasty = [
                "[", "{", "]]", "'", "\"", " # [", "a: [", "- [", "|", "> {", "\n[[", "x",
            ];
            let n = 1 + next(seed) % 4;
            Value::String((0..n).map(|_| nasty[next(seed) % nasty.len()]).collect())
        }
        let mut v = leaf(seed);
        for _ in 0..depth {
            v = if next(seed).is_multiple_of(2) {
                Value::Sequence(vec![leaf(seed), v, leaf(seed)])
            } else {
                let mut m = serde_yaml::Mapping::new();
                m.insert(leaf(seed), leaf(seed));
                m.insert(leaf(seed), v);
                Value::Mapping(m)
            };
        }
        v
    }

    #[test]
    fn never_underestimates_the_depth_of_real_yaml_and_json() {
        let mut seed = 7;
        for depth in (1..=40).chain(66..=90) {
            for _ in 0..3 {
                let v = nested(depth, &mut seed);
                for text in [
                    serde_yaml::to_string(&v).unwrap(),
                    serde_json::to_string(&v).unwrap(),
                    serde_json::to_string_pretty(&v).unwrap(),
                ] {
                    // The scan only bounds depth: the text must be real YAML.
                    assert!(serde_yaml::from_str::<serde_yaml::Value>(&text).is_ok());
                    assert_eq!(depth_ok(&text), depth <= 40, "depth {depth}:\n{text}");
                }
            }
        }
    }
}
