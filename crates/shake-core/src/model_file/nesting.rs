//! A linear pre-scan that bounds how deeply the model text nests before any
//! YAML parser sees it. The parsers' cost grows faster than linearly with
//! depth (100 000 nested `[` took 38 s to reject), while a model file nests
//! about five levels deep; text nesting deeper than [`MAX_NESTING_DEPTH`] is
//! rejected at the line where the limit is passed, after one pass over the
//! bytes.
//!
//! Depth counts open block collections (by indentation, including compact
//! `- - x` sequences) plus open flow collections (`[`, `{`). Comments, quoted
//! scalars and block scalars (`|`, `>`) are skipped, so brackets inside text
//! do not count. The count may overestimate (a plain multi-line scalar whose
//! continuation line starts with `[`), never underestimate the depth of
//! flow collections.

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
    let mut block: Vec<usize> = Vec::new();
    let mut flow = 0usize;
    let mut carry = Carry::None;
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
        let mut i = 0;
        let mut node_start = true;
        // Column of the node that owns a block scalar on this line.
        let mut owner = indent;
        if flow == 0 && matches!(carry, Carry::None) {
            if blank || b[indent] == b'#' {
                continue;
            }
            if b.starts_with(b"---") || b.starts_with(b"...") {
                block.clear();
                i = 3;
            } else {
                while block.last().is_some_and(|&c| c > indent) {
                    block.pop();
                }
                if block.last().is_none_or(|&c| c < indent) {
                    block.push(indent);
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
                    }
                } else if q == b'"' && c == b'\\' {
                    i += 1;
                } else if q == b'"' && c == b'"' {
                    carry = Carry::None;
                    node_start = false;
                }
                i += 1;
                continue;
            }
            if c == b' ' || c == b'\t' || c == b'\r' {
                i += 1;
                continue;
            }
            if c == b'#' && (i == 0 || is_blank(b.get(i - 1))) {
                break;
            }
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
                    b':' | b'?' if is_blank(b.get(i + 1)) => node_start = true,
                    b'\'' | b'"' if node_start => carry = Carry::Quote(c),
                    _ => node_start = false,
                }
            } else if node_start {
                match c {
                    b'-' | b'?' if is_blank(b.get(i + 1)) => {
                        if block.last().is_none_or(|&top| top < i) {
                            block.push(i);
                        }
                        owner = i;
                    }
                    b':' if is_blank(b.get(i + 1)) => {}
                    b'[' | b'{' => flow = 1,
                    b'\'' | b'"' => {
                        owner = i;
                        carry = Carry::Quote(c);
                    }
                    b'|' | b'>' => {
                        carry = Carry::BlockScalar {
                            owner,
                            content: None,
                        };
                        break;
                    }
                    b'&' | b'!' => {
                        while i + 1 < b.len() && !is_blank(b.get(i + 1)) {
                            i += 1;
                        }
                    }
                    _ => {
                        owner = i;
                        node_start = false;
                    }
                }
            } else if c == b':' && is_blank(b.get(i + 1)) {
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
        ] {
            assert!(depth_ok(&text), "{text}");
        }
        // A block scalar ends where its indentation does.
        assert!(!depth_ok(&format!("- k: |\n    x\n  j: {many}\n")));
    }
}
