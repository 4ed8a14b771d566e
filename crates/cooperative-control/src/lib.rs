//! # graspless-cooperative-control
//!
//! Cooperative dynamic pushing (thesis ch. 5 and 6). **Not yet implemented**: this crate is a
//! placeholder that compiles so the workspace layout is complete. It will hold:
//!
//! - the pushed plant: the part's rigid-body dynamics under agent contact forces and the
//!   support friction from `graspless-geometry` (eqs. (5.1)–(5.2));
//! - wrench matrices built from contact points and normals (eqs. (5.23)–(5.25), see ERRATA 15);
//! - the backstepping controller with QP force distribution (ch. 5, clarabel);
//! - the H-infinity controller with min-max LP force distribution (ch. 6);
//! - a closed-loop simulator that checks both.
//!
//! ```
//! assert_eq!(graspless_cooperative_control::IMPLEMENTED, false);
//! ```

/// Whether the chapter 5–6 methods are implemented yet.
pub const IMPLEMENTED: bool = false;
