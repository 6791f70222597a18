//! Zero-velocity detectors: SHOE, ARED, AMVD, MBGTD (sliding and block windows).
