//! The integration tests, one test binary (issue 24): each former `tests/<name>.rs` is the
//! module `<name>` here (`tests/it/<name>.rs`), so a test's full name is `<name>::<test>` and
//! `cargo test --release --test it -- <name>::` runs one suite. One binary links once instead
//! of once per file (BENCHMARKS.md, "Test suite build").
//!
//! The shared helpers: `common` (independent references, the catalogue of reference problems,
//! the proptest configuration), `cli_common` (the working directory, runner and readers of
//! the tests that run `rheodyn` as a child process), `text_boxes` (the text-box width model,
//! the library's test support file itself) and `svg_layout` (the layout checker of every plot
//! kind built on it, which `plot_layout` runs). The binary needs the `cli` feature (Cargo.toml),
//! which implies `hdf5`.

mod cli_common;
mod common;
mod svg_layout;
#[path = "../../src/output/runup_plot/text_boxes.rs"]
mod text_boxes;

mod accuracy;
mod arrow_solve;
mod campbell_waterfall;
mod case_errors;
mod case_errors_datasheet;
mod case_errors_lengths;
mod case_errors_values;
mod case_fuzz;
mod case_guards;
mod case_rotor;
mod case_valid_variants;
mod channels;
mod checkpoint;
mod cli;
mod cli_checkpoint;
mod cli_engineering;
mod cli_no_rotor;
mod cli_run_end;
mod cli_run_up;
mod cli_tables;
mod cli_uff;
mod cross_validation;
mod datasheet_fit;
mod derived_quantities;
mod disk_full;
mod disk_full_sweep;
mod foundation_motion;
mod foundation_records;
mod frequency_arrow;
mod frequency_closed_form;
mod frequency_modes;
mod frequency_reference;
mod frf;
mod guards;
mod history;
mod html_report;
mod kernel_weights;
mod multi_term;
mod output_lifecycle;
mod output_live_run;
mod output_roundtrip;
mod output_safety;
mod paper_reproduction;
mod plans;
mod plans_rules;
mod plot_layout;
mod run_up;
mod run_up_plot;
mod shock;
mod spec_layout;
mod stdout_full;
mod study;
mod study_resume;
mod study_safety;
mod time_domain;
mod tune_check;
mod verdict;
mod work_estimates;
