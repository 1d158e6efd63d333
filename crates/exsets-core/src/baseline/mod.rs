//! The baselines the example sets are measured against: what the paper calls the "full
//! network" (one RBF over every example), for shapes ([`GlobalRbf`]) and images
//! ([`GlobalImageRbf`]), and a local network on the nearest examples ([`LocalRbf`]).
//!
//! They answer every query, and blend elbow-up with elbow-down where the examples hold both.

mod image;
mod shape;

pub use image::GlobalImageRbf;
pub use shape::{GlobalRbf, LocalRbf};
