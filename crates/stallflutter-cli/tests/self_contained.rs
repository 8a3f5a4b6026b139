//! The repository is self-contained: no tracked file refers to the project's input folder
//! beside the repository (the data the project uses are vendored in `data/`, see
//! `data/README.md`), and the vendored files the tests, README and docs read are present.
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The tracked files (`git ls-files`), or, outside a git checkout, every file below the root
/// except `target/` and `.git/`.
fn files() -> Vec<PathBuf> {
    let root = root();
    if let Ok(out) = Command::new("git")
        .arg("-C")
        .arg(&root)
        .args(["ls-files", "-z"])
        .output()
    {
        if out.status.success() && !out.stdout.is_empty() {
            return out
                .stdout
                .split(|b| *b == 0)
                .filter(|p| !p.is_empty())
                .map(|p| root.join(String::from_utf8_lossy(p).as_ref()))
                .collect();
        }
    }
    let mut all = Vec::new();
    let mut stack = vec![root];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("readable directory").flatten() {
            let p = e.path();
            let name = e.file_name();
            if p.is_dir() {
                if name != "target" && name != ".git" {
                    stack.push(p);
                }
            } else {
                all.push(p);
            }
        }
    }
    all
}

#[test]
fn no_tracked_file_refers_to_the_input_folder_beside_the_repository() {
    // Built from pieces so that this file does not match itself.
    let needles = [format!("..{}shared", '/'), format!("/work{}shared", '/')];
    let files = files();
    assert!(files.len() > 50, "found only {} files", files.len());
    let mut offenders = Vec::new();
    for f in &files {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue; // binary files (figures)
        };
        for (i, line) in text.lines().enumerate() {
            if needles.iter().any(|n| line.contains(n.as_str())) {
                offenders.push(format!("{}:{}: {}", f.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(
        offenders.is_empty(),
        "files refer to the input folder instead of the vendored data/ (see data/README.md):\n{}",
        offenders.join("\n")
    );
}

#[test]
fn vendored_data_is_present_with_its_provenance() {
    let data = root().join("data");
    let readme = std::fs::read_to_string(data.join("README.md")).expect("data/README.md");
    for f in [
        "mcalister1982/frame_7021.csv",
        "mcalister1982/frame_7110.csv",
        "mcalister1982/frame_9221.csv",
        "mcalister1982/frame_10022.csv",
        "mcalister1982/frame_10108.csv",
        "mcalister1982/frame_10208.csv",
        "reference/model-spec.md",
        "openfast-ua/DU21_A17.dat",
    ] {
        let p = data.join(f);
        let meta = std::fs::metadata(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(
            meta.len() > 1000,
            "{} is only {} bytes",
            p.display(),
            meta.len()
        );
        let name = f.rsplit('/').next().unwrap_or(f);
        assert!(
            readme.contains(name),
            "data/README.md does not describe {f}"
        );
    }
    // Every measured frame names its source and its test conditions in its header.
    for e in std::fs::read_dir(data.join("mcalister1982")).expect("data/mcalister1982") {
        let p = e.expect("entry").path();
        let text = std::fs::read_to_string(&p).expect("text");
        assert!(text.starts_with("# NACA 0012"), "{}", p.display());
        assert!(text.contains("NASA TM-84245"), "{}", p.display());
        assert!(text.contains("mach="), "{}", p.display());
    }
}
