//! MuJoCo MJCF export of Stewart platform models.
