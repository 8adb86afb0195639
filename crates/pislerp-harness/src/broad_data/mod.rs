//! The BROAD data set, shared by `pislerp broad` and `pislerp sweep`: a data directory's trials
//! and groups ([`trials`]), one trial read and converted to NED/FRD/nT ([`reader`]), and BROAD's
//! scoring of an estimate against the optical truth ([`score`]).

pub(crate) mod reader;
pub(crate) mod score;
pub(crate) mod trials;
