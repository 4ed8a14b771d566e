//! Shared helpers of the cross-crate tests in `tests/tests/`: an independent reference
//! slider for chapter 4 ([`mod@reference`]).

pub mod reference;
