//! From a bred robot to things outside the app: the build bundle (blueprint tables, parts
//! list, assembly steps, glTF, STL and a MuJoCo model), the one block palette every drawing
//! uses, and pictures rendered offscreen.

pub mod blueprint;
pub mod bundle;
pub mod mesh;
mod mjcf;
pub mod palette;
pub mod picture;

pub use bundle::{ExportError, ExportFolder, export_chosen, write_bundle, write_mjcf};
pub use mjcf::{body_name, hinge_name, mjcf};
