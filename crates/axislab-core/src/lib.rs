//! axislab-core: the time-stepped numerics of axislab, in plain Rust.
//!
//! Plants ([`axis`]), integration ([`integrate`]), discrete linear blocks ([`lti`]) and the
//! sampled-data loop around them ([`sampled_loop`]), discrete controllers ([`control`]), the slave's
//! interpolation ([`interp`]), state-line strategies ([`feed_hold`]), the N-axis master/slave loop
//! ([`machine`]), many runs of it at once ([`batch`]) and path-error metrics ([`metrics`], searched through a [`segment_tree`]). The Python package `axislab` drives these through
//! the `axislab-py` bindings; this crate never reads files or prints.
//! Sampled move profiles and input shaping ([`profile`]) give the simulations their references.
//! Every call checks its input and refuses, with one [`Error`], anything outside its domain or over its
//! allocation budget ([`budget`]).

// `!(x <= limit)` is this crate's NaN-aware comparison: it refuses NaN with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod budget;
pub mod error;

pub mod actuator;
pub mod axis;
pub mod batch;
pub mod control;
pub mod feed_hold;
pub mod integrate;
pub mod interp;
pub mod lti;
pub mod machine;
pub mod metrics;
pub mod profile;
pub mod sampled_loop;
pub mod segment_tree;

pub use error::{Error, Result};
