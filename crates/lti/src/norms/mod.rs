//! System norms: continuous L1 and discrete l1 (the induced L∞→L∞ gains that decide the L1
//! conditions (3.22)), H2 and Hinf.

pub mod h2;
pub mod hinf;
pub mod l1;
