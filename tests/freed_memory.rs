//! Fresh pages a frame, in a process of its own: page faults are counted for the whole process,
//! so tests beside it (as in tests/gpu.rs, where they run in parallel) would add theirs.

use shading_explorer::render::gpu::{Offscreen, keep_freed_memory, or_skip};

/// The minor page faults of this process so far (field 10 of Linux's /proc/self/stat).
fn minor_faults() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after_name = &stat[stat.rfind(')')? + 2..];
    after_name.split_whitespace().nth(7)?.parse().ok()
}

/// Lavapipe frees a frame's bins after it. At glibc's default the heap was trimmed and the
/// next frame faulted them back in: about 2,300 fresh pages a frame for the plate at 640x360
/// (3,450 at 1280x720, a quarter of the frame). With `keep_freed_memory` it is about 30.
#[test]
fn plate_frames_reuse_the_memory_the_last_frame_freed() {
    keep_freed_memory();
    let Some(mut gpu) = or_skip(Offscreen::new()) else {
        return;
    };
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/redbook-teapots.toml");
    let scene = shading_explorer::scene::load(std::path::Path::new(path)).expect("the shipped plate loads");
    for _ in 0..5 {
        gpu.draw(&scene, 640, 360);
    }
    let Some(before) = minor_faults() else { return };
    for _ in 0..10 {
        gpu.draw(&scene, 640, 360);
    }
    let per_frame = (minor_faults().unwrap_or(before) - before) / 10;
    assert!(per_frame < 300, "{per_frame} fresh pages a frame");
}
