//! The scalar the robot code is generic over: `ocp_ad::Scalar` (`f64`, `Dual`, `HyperDual`,
//! `Expr`), re-exported.

pub use ocp_ad::Scalar;
