//! SIGINT handling of the staging directories (its own test binary: `remove_temporaries`
//! makes every later commit of the process fail).

use edl_study::staging::{Staging, remove_temporaries};

#[test]
fn interrupt_removes_staging_and_leaves_out_untouched() {
    let root = std::env::temp_dir().join(format!("edl-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let out = root.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("runs.csv"), "previous").unwrap();
    let staging = Staging::begin(&out).unwrap();
    std::fs::write(staging.dir().join("runs.csv"), "new").unwrap();
    let tmp = staging.dir().to_path_buf();
    assert!(tmp.is_dir());
    // What the CLI's Ctrl-C handler calls.
    remove_temporaries();
    assert!(!tmp.exists(), "the staging directory must be gone");
    assert!(
        staging.commit().is_err(),
        "an interrupted run must not commit"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("runs.csv")).unwrap(),
        "previous"
    );
    let _ = std::fs::remove_dir_all(&root);
}
