//! stewart-multibody
