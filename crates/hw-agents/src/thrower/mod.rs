//! The 1-DoF fence thrower (§4.3.2, Figs. 4.4–4.5): the hardware and its PD loop
//! ([`hardware`]), the agent that turns a planned release into ω, L, θ₂ and θ₁ ([`agent`]),
//! and its simulated back end ([`simulator`]).

pub mod agent;
pub mod hardware;
pub mod simulator;

pub use agent::{FenceThrowerAgent, ThrowPlan, ThrowSetup, ThrowerCommand};
pub use hardware::{FenceThrower, PdLoop};
pub use simulator::{ServoSample, ThrowRun, ThrowStatus, ThrowerSimulator};
