//! Evaluation against motion capture: pyshoe heading alignment, ARMSE, RMSE, Umeyama 2D.
