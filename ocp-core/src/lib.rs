//! ocp-core: the modelling language for optimal control problems
//!
//! ```text
//! min  phi(x(t0), x(tf), t0, tf, p) + int_t0^tf L(x, u, p, t) dt
//! s.t. x' = f(x, u, p, t),  c_lo <= c(x, u, p, t) <= c_hi,  b_lo <= b(x(t0), x(tf), t0, tf, p) <= b_hi
//! ```
#![warn(missing_docs)]
