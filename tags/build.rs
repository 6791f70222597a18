//! Link Debian's split AprilTag library. `apriltag-sys` finds `libapriltag` via
//! pkg-config, whose `apriltag.pc` names only `-lapriltag`; the image and matrix
//! helpers (`image_u8_create`, ...) live in `libapriltag-utils`, so link it too.
fn main() {
    println!("cargo:rustc-link-lib=dylib=apriltag-utils");
}
