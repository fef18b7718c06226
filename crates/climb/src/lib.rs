//! stewart-climb
