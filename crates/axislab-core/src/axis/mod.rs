//! Plant models, one file each.

pub mod dc_servo;
pub mod hybrid;
pub mod table;

pub use dc_servo::{Dac, DcServo, DcServoParams, Disturbance, DisturbanceVariable, Encoder, THESIS_AXIS, THESIS_DAC, THESIS_ENCODER};
pub use hybrid::{HybridInput, HybridParams, HybridState};
