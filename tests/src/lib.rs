//! Shared helpers of the cross-crate tests in `tests/tests/`: independent references that
//! share no code with what they judge — a reference slider for chapter 4
//! ([`mod@reference`]), its stage-3 sibling on two platforms with a time-varying tilt
//! ([`mod@reference_tilt`]), a reference quasi-static pusher for the virtual fence and the
//! gripper ([`mod@quasi_static`]), a pushed-motion reference for the closed loop
//! ([`mod@pushed_reference`]) and a pivoted-swing reference for the fence thrower
//! ([`mod@pivoted_reference`]), all on one cell cloud ([`mod@cell_cloud`]).

pub mod cell_cloud;
pub mod outline;
pub mod pivoted_reference;
pub mod pushed_reference;
pub mod quasi_static;
pub mod reference;
pub mod reference_tilt;
