//! Ingredients that mix (issue 18): the named ingredients that share the rice's volume as
//! fields (`ingredient.rs`), and how mixed they are (`lacey.rs`, the Lacey index).

pub mod ingredient;
pub mod lacey;
