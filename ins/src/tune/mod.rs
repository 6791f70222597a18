//! Zero-velocity truth from motion capture, precision/recall and F-beta threshold sweeps.
