//! The map readers as a user meets them, in one test crate: hostile and damaged inputs (`fuzz`) and the
//! real maps shipped in `maps/real/` (`real`).

mod fuzz;
mod real;
