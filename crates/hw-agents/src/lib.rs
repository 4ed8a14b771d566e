//! # graspless-hw-agents
//!
//! The agents that execute graspless plans (thesis §1.1, 2.4, 3.6, 4.3). **Not yet
//! implemented**: this crate is a placeholder that compiles so the workspace layout is
//! complete. It will hold the two-mode mobile robot (R/P primitives, ch. 2), the two-finger
//! gripper acting as a virtual fence (ch. 3), the 1-DoF fence thrower that releases a part at
//! a planned velocity (ch. 4) and the force-controlled pushers (ch. 5–6), each turning a plan
//! from a method crate into commands and executing them on that crate's simulator.
//!
//! ```
//! assert_eq!(graspless_hw_agents::IMPLEMENTED, false);
//! ```

/// Whether the agents are implemented yet.
pub const IMPLEMENTED: bool = false;
