//! stewart-kinematics
