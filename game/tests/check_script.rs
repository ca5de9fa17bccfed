//! `meadow --check-script`: valid files pass, every error of a bad one is
//! printed with file:line:column, and the exit status says which.

use std::process::Command;

fn meadow(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_meadow"))
        .args(args)
        .output()
        .expect("meadow runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn valid_and_invalid_scripts() {
    let dir = std::env::temp_dir().join(format!("meadow-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.script");
    std::fs::write(&good, "0, 10 MOVE \"SUN\" BY 0, -5\n").unwrap();
    let bad = dir.join("bad.script");
    std::fs::write(&bad, "0, 10 SPIN \"SUN\"\n5, 1 MOVE \"SUN\" BY 1, 1\n").unwrap();

    let (code, out, _) = meadow(&["--check-script", good.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert_eq!(out.trim(), format!("{}: ok (1 statements)", good.display()));

    let (code, _, err) = meadow(&[
        "--check-script",
        good.to_str().unwrap(),
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    let b = bad.display();
    assert!(
        err.contains(&format!("{b}:1:7: unknown action `SPIN`")),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "{b}:2:4: the end frame 1 comes before the start frame 5"
        )),
        "{err}"
    );
    // Each report ends its caret line: the next starts on a line of its own.
    assert!(err.contains(&format!("^^^^\n{b}:2:4: ")), "{err}");
    assert!(
        err.lines()
            .all(|l| l.starts_with(&*b.to_string()) || l.starts_with("    ")),
        "{err}"
    );

    let (code, _, err) = meadow(&[
        "--check-script",
        dir.join("missing.script").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("missing.script: "), "{err}");
    assert_eq!(meadow(&["--check-script"]).0, 2);
    std::fs::remove_dir_all(&dir).ok();
}
