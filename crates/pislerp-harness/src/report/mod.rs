//! The outputs of estimator runs over one stream, shared by `pislerp run` and `pislerp
//! estimate`: the estimate CSVs and summary.json ([`output`]), the PNG plots ([`plots`]) and the
//! printed error table ([`error_table`]).

pub(crate) mod error_table;
pub(crate) mod output;
pub(crate) mod plots;
