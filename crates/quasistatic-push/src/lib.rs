//! # graspless-quasistatic-push
//!
//! Quasi-static pushing (thesis ch. 2 and 3): time-optimal two-mode stable-push planning,
//! two-agent virtual-fence push planning, and a quasi-static simulator that checks them.
//! Work in progress.
