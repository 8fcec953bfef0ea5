//! ocp-ad: symbolic expression graphs (hash-consed DAGs) compiled to flat tapes, with exact
//! sparse Jacobians and Hessians, and dual numbers for forward mode.
#![warn(missing_docs)]
