//! stewart-suspension
