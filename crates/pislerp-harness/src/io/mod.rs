//! The input and output rules every command shares, so that they hold everywhere by
//! construction:
//!
//! - [`atomic`]: every output is written to a temporary file beside it and renamed into place,
//!   so a reader sees the old file or the new one, whole; temporary files an interrupted run left
//!   behind are removed by the next write of the same output.
//! - [`output_dir`]: the folder of every output created with its missing parents, or one error
//!   line naming the option.
//! - [`same_file`]: no output may be an input or another output (canonical paths, and device and
//!   inode where the file exists).
//! - [`limits`]: sizes refused up front (samples, rows, runs, input bytes), each with a message
//!   naming the key, the size it implies and the limit.
//! - [`json`]: summaries written atomically, refused if a NaN would reach them.
//! - [`text_file`]: reading a text input (TOML configs) within its size limit, and TOML errors
//!   folded into one line naming the file.
//! - [`stream`]: the sensor-stream CSV every command reads or writes: columns by name, errors
//!   naming line and column.
//! - [`csv_numbers`]: the digits of the CSV numbers (compact per column class, or full).
//! - [`table`]: the printed tables (blocks of columns, widths from the longest cell).
//! - [`progress`]: the progress bar on standard error.

pub(crate) mod atomic;
pub(crate) mod csv_numbers;
pub(crate) mod json;
pub(crate) mod limits;
pub(crate) mod output_dir;
pub(crate) mod progress;
pub(crate) mod same_file;
pub mod stream;
pub(crate) mod table;
pub(crate) mod text_file;

pub(crate) use atomic::{OutputFile, clean_leftover_temps, replace_atomically, write_atomically};
pub(crate) use json::write_json;
pub(crate) use output_dir::{create_output_dir, create_parent_dir};
pub(crate) use same_file::check_distinct;
pub(crate) use text_file::{one_line, read_toml};
