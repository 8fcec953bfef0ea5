//! robotics: rigid-body kinematics and dynamics generic over the scalar, sphere collision
//! models, and the examples of Zhao (2018).
#![warn(missing_docs)]
