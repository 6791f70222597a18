//! Motion classification: windows, features, RBF SVM, models.
