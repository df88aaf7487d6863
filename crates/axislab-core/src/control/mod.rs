//! Discrete controllers.

pub mod lead_lag;

pub use lead_lag::LeadLag;
