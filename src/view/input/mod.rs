//! What the person does with the keyboard, the pointer and the camera, turned into
//! [`super::actions::UiAction`]s (and the camera's own orbit, pan and zoom).

pub mod camera;
pub mod keys;
pub mod picking;
