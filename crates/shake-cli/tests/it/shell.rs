//! `shake-cli completions` and `shake-cli man`: generated from the command
//! line's definition; the bash script parses and completes every command,
//! and every command has a man page that names its options.

use crate::common::*;

const COMMANDS: [&str; 13] = [
    "run",
    "compare",
    "check",
    "convert",
    "export",
    "modes",
    "idle",
    "static",
    "engine",
    "example",
    "fit-mount",
    "ride",
    "study",
];

#[test]
fn the_bash_script_parses_and_knows_every_command() {
    let t = tmp();
    let r = shake(t.path(), &["completions", "bash"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for c in COMMANDS {
        assert!(r.stdout.contains(c), "{c} missing");
    }
    let script = write(t.path(), "shake-cli.bash", &r.stdout);
    let parsed = std::process::Command::new("bash")
        .arg("-n")
        .arg(&script)
        .output()
        .expect("bash runs");
    assert!(
        parsed.status.success(),
        "{}",
        String::from_utf8_lossy(&parsed.stderr)
    );
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let r = shake(t.path(), &["completions", shell]);
        assert_eq!(r.code, 0, "{shell}: {}", r.stderr);
        assert!(r.stdout.contains("shake-cli"), "{shell}");
    }
    assert_bad_input(
        t.path(),
        &[(vec!["completions", "tcsh"], "invalid value 'tcsh'")],
    );
}

#[test]
fn every_command_has_a_man_page() {
    let t = tmp();
    let top = shake(t.path(), &["man"]);
    assert_eq!(top.code, 0, "{}", top.stderr);
    assert!(top.stdout.starts_with(".ie") && top.stdout.contains(".TH shake-cli 1"));
    for c in COMMANDS {
        let r = shake(t.path(), &["man", c]);
        assert_eq!(r.code, 0, "{c}: {}", r.stderr);
        assert!(r.stdout.contains(&format!(".TH shake-cli-{c} 1")), "{c}");
        assert!(r.stdout.contains("\\-\\-help"), "{c}: no options");
    }
    let run = shake(t.path(), &["man", "run"]).stdout;
    assert!(run.contains("\\-\\-format") && run.contains("shake\\-cli run"));
    assert_bad_input(t.path(), &[(vec!["man", "nope"], "no such command")]);
}
