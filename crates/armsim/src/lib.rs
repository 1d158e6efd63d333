//! The paper's synthetic arm world.
//!
//! Depends only on `exsets-core`'s plain data types.
