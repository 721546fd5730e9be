//! Standard output closed early (`rotorsid ... | head -1`): the command ends
//! quietly with success instead of panicking on the broken pipe.

use std::process::{Command, Stdio};

#[test]
fn closed_stdout_ends_quietly_with_success() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotorsid"))
        .args(["linearize", "--blade", "nm80", "--aero", "off"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end at once: the command needs milliseconds (build the
    // blade, linearize) before its first write, which then meets a closed
    // pipe (EPIPE; Rust ignores SIGPIPE), where `println!` would panic.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(out.status.success(), "{:?}: {stderr}", out.status);
}
