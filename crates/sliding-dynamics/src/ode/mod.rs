//! Explicit Runge–Kutta integration on fixed-size states.
//!
//! The slide simulator integrates an autonomous system `y' = f(y)` (the reparametrised
//! eq. (4.19), see [`crate::simulator`]) with the Dormand–Prince 5(4) pair: an embedded error
//! estimate for step-size control and a fourth-order continuous extension (dense output) for
//! events and sampling. Only the first `n_err` components enter the error norm, so a bundle of
//! perturbed copies can ride along on the nominal trajectory's steps (internal numerical
//! differentiation).

mod dopri5;

pub(crate) use dopri5::{step_factor, Dense, Dopri5};
