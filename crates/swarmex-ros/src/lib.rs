//! swarmex on ROS 2: a multi-robot exploration coordinator that plans every robot of a team with
//! swarmex's strategies, in pure Rust over DDS (ros2-client and RustDDS: no ROS installation needed).
//!
//! - [`msgs`]: the ROS 2 messages it speaks, as structs laid out like their definitions.
//! - [`frames`]: the TF tree and planar poses.
//! - [`occupancy`]: occupancy grids as received, merged, and read into the map the planners see.
//! - [`coordinator`]: the coordinator apart from DDS (messages in, commands out).
//! - [`params`]: its parameters.
//! - [`markers`]: what RViz is shown.
//! - [`node`]: the coordinator on DDS, the `swarmex ros` command.
//! - [`team`]: a simulated team of Nav2 robots on DDS, for trying the coordinator without robots and
//!   for the tests.
//! - [`bench`]: the coordinator's latency from a map message to goals (`swarmex bench --ros`).
//! - [`dds`]: what both share of DDS (participants, QoS, topics).
#![forbid(unsafe_code)]

pub mod bench;
pub mod coordinator;
pub mod dds;
pub mod frames;
pub mod markers;
pub mod msgs;
pub mod node;
pub mod occupancy;
pub mod params;
pub mod team;
