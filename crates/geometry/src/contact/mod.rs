//! Contact mechanics of a part with agents: point contacts, friction cones and wrench
//! matrices (ch. 5), the wrench-cone membership margin (§2.1's stable pushing), and the
//! two-finger virtual fence (§3.2.2).
//!
//! - [`point`]: [`PointContact`] (point, inward normal, μ), its tangent, wrench, wrench
//!   matrix (5.2) and friction-cone edges; [`wrench_matrix`] of a set of contacts.
//! - [`cone`]: [`cone::cone_margin`], the signed depth of a wrench in a cone of wrenches.
//! - [`two_point`]: two-finger contact, depth and width functions, complete-push test and
//!   equilibrium orientations with their virtual edges (eqs. (3.7)–(3.11)).

pub mod cone;
pub mod point;
pub mod two_point;

pub use cone::{cone_margin, ConeMargin};
pub use point::{wrench_matrix, PointContact};
pub use two_point::{
    contact_at, contact_at_orientation, depth_function, equilibria, inside_straight_pieces,
    second_contact, Equilibrium, FingerSpacing, TwoPointContact,
};
