//! The cooking tool in the second hand (へら, お玉; chapter 5's 盛り付け): its shapes and the
//! push and scoop (`shape`), and the held tool with its own heap of rice (`tool`).

pub mod shape;
pub mod tool;
