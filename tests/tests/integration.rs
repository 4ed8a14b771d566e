//! The crate's integration tests, one module per file, linked into one test binary
//! (one link and one copy of the dependencies' generic code instead of one per file:
//! CI minutes). Run one file's tests with `cargo test --test integration FILE::`.

mod agents_gripper;
mod agents_mobile_robot;
mod agents_thrower;
mod closed_loop_reference;
mod fence_reference;
mod gripper_reference;
mod reference_pusher;
mod reference_slider;
mod scenario_files;
mod sliding_errata;
mod sliding_random_parts;
mod sliding_reference;
mod sliding_reference_hunt;
mod stable_push_integration;
mod stable_push_optimality;
mod stable_push_stability;
mod stage3_reference;
mod thrower_swing_reference;
mod tidy;
mod transfer_corrected;
mod transfer_slide;
mod transfer_tracked;
