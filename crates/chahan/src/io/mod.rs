//! Recordings (JSON Lines), the scene in their header, and the one replay loop every target
//! shares.

mod json_fields;
pub mod recorded_scene;
pub mod recording;
pub mod replay;
