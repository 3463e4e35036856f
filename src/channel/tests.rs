//! Every channel the producers emit has an id; ids and names are unique and the id → channel
//! derivation reproduces every emitted channel; spot checks against the SPEC §6 names.

use std::collections::HashMap;
use std::path::Path;

use super::*;
use crate::evaluation::RunUp;
use crate::frequency::{solve_response, Channels, ResponseTable};
use crate::model::{Case, Rotor};
use crate::settings::{HistoryMethod, TimeSettings, TimeStep};
use crate::time::Integrator;

const CASES: [&str; 6] = [
    "cases/paper_machine.toml",
    "cases/paper_machine_3dof.toml",
    "cases/paper_machine_startup.toml",
    "cases/paper_machine_startup_two_mass.toml",
    "cases/two_mass_absorber.toml",
    "cases/sdof.toml",
];

/// The channel tables of a case: trace, tracking, tracking CSV, response, compared.
fn tables(case: &Case, model: &Model) -> Vec<(&'static str, Vec<Channel>)> {
    let settings =
        TimeSettings::new(TimeStep::new(1e-3).unwrap(), 0.1, HistoryMethod::Direct, 10).unwrap();
    let integ = Integrator::new(model, Rotor::Constant { speed_hz: 10.0 }, settings).unwrap();
    let run_up = RunUp::new(model, &case.evaluation, &integ);
    let tracking = run_up.tracker().channels();
    let freqs = [5.0, 10.0, 20.0];
    let q = solve_response(model, &freqs, 1);
    vec![
        ("trace", integ.channels()),
        ("tracking csv", tracking_csv(&tracking).0),
        ("tracking", tracking),
        (
            "response",
            ResponseTable::new(model, &freqs, &q, 1).channels(),
        ),
        ("compared", Channels::new(model).channels),
    ]
}

fn load(path: &str) -> (Case, Model) {
    let case = Case::load(Path::new(path)).unwrap();
    let model = Model::build(&case).unwrap();
    (case, model)
}

#[test]
fn every_emitted_channel_has_a_unique_id_and_its_id_derives_it() {
    for path in CASES {
        let (case, model) = load(path);
        // over every table written to an HDF5 file: id → path and path → id are functions
        let mut by_id: HashMap<ChannelId, (&str, String)> = HashMap::new();
        let mut by_path: HashMap<String, ChannelId> = HashMap::new();
        let tables = tables(&case, &model);
        for (table, channels) in &tables {
            assert!(!channels.is_empty(), "{path} {table}");
            let mut ids = HashMap::new();
            let mut names = HashMap::new();
            let mut paths = HashMap::new();
            for (i, c) in channels.iter().enumerate() {
                let id =
                    c.id.unwrap_or_else(|| panic!("{path} {table}: {} has no id", c.path));
                assert_eq!(ids.insert(id, i), None, "{path} {table}: {id:?} twice");
                assert_eq!(
                    names.insert(&c.csv_name, i),
                    None,
                    "{path} {table}: {}",
                    c.csv_name
                );
                assert_eq!(paths.insert(&c.path, i), None, "{path} {table}: {}", c.path);
                assert_eq!(position(channels, id), Some(i));
                assert_eq!(ChannelIndex::new(channels).get(id), Some(i));
                if *table == "tracking csv" {
                    continue; // renamed columns of the tracking table (below)
                }
                // the one derivation reproduces the channel exactly: path, CSV name, units,
                // description, id
                assert_eq!(id.channel(&model).as_ref(), Some(c), "{path} {table}");
                if let Some((t, p)) = by_id.insert(id, (table, c.path.clone())) {
                    panic!("{path}: {id:?} in {t} at {p} and in {table} at {}", c.path);
                }
                if let Some(other) = by_path.insert(c.path.clone(), id) {
                    panic!("{path}: {} names {other:?} and {id:?}", c.path);
                }
            }
        }
        // the tracking CSV: the tracking table's columns (time and speed once), same ids
        let tracking = &tables[2].1;
        let csv = &tables[1].1;
        let orders = model.orders.len();
        assert_eq!(csv.len(), tracking.len() - 2 * (orders - 1), "{path}");
        for c in csv {
            let t = &tracking[position(tracking, c.id.unwrap()).unwrap()];
            assert_eq!(
                (&c.path, &c.units, &c.long_name),
                (&t.path, &t.units, &t.long_name)
            );
            if c.id.unwrap().measure == Measure::Value {
                assert!(
                    c.csv_name == "time" || c.csv_name == "speed_hz",
                    "{}",
                    c.csv_name
                );
            } else {
                assert_eq!(format!("tracking.{}", c.csv_name), t.csv_name);
            }
        }
    }
}

/// The ids the producers use name the SPEC §6 layout (independent reference: the names as
/// SPEC writes them).
#[test]
fn ids_name_the_spec_layout() {
    let (case, model) = load("cases/paper_machine.toml");
    let tables = tables(&case, &model);
    let find = |t: usize, id: ChannelId| {
        let c = &tables[t].1;
        c[position(c, id).unwrap_or_else(|| panic!("{id:?} in {}", tables[t].0))].clone()
    };
    let p3 = model
        .observers
        .iter()
        .position(|o| o.name == "paw3")
        .unwrap();
    let a2 = model.absorbers.iter().position(|a| a.name == "A2").unwrap();
    let s4 = case.supports.iter().position(|s| s.name == "paw4").unwrap();
    let acc = ChannelId::point(p3, Quantity::Acceleration, Dof::Z);
    let c = find(0, acc);
    assert_eq!(
        (c.path.as_str(), c.csv_name.as_str()),
        ("observe/paw3/acceleration/z", "observe.paw3.acceleration.z")
    );
    assert_eq!(c.units, "m s-2");
    assert_eq!(find(0, ChannelId::TIME).path, "time");
    assert_eq!(find(0, ChannelId::ROTOR_SPEED).path, "rotor/speed_hz");
    assert_eq!(find(0, ChannelId::ROTOR_ANGLE).path, "rotor/phase_rad");
    let ry = find(0, ChannelId::body(Quantity::Velocity, Dof::Ry));
    assert_eq!(
        (ry.path.as_str(), ry.units.as_str()),
        ("body/velocity/ry", "rad s-1")
    );
    assert_eq!(
        find(0, ChannelId::stroke(a2, 0)).path,
        "absorbers/A2/1/stroke"
    );
    assert_eq!(
        find(0, ChannelId::absorber_mass(a2, 0)).path,
        "absorbers/A2/1/displacement"
    );
    assert_eq!(
        find(0, ChannelId::support_force(s4, Dof::Z)).path,
        "supports/paw4/force/z"
    );
    assert_eq!(
        find(0, ChannelId::foundation_force(Dof::Z)).path,
        "foundation/force/z"
    );
    let t = find(2, acc.tracked(1).amplitude());
    assert_eq!(
        t.path,
        "tracking/order1/observe/paw3/acceleration/z/amplitude"
    );
    assert_eq!(t.units, "m s-2");
    assert_eq!(find(2, acc.tracked(1).phase()).units, "deg");
    assert_eq!(
        find(2, ChannelId::TIME.tracked(1)).path,
        "tracking/order1/time"
    );
    assert_eq!(
        find(1, acc.tracked(1).amplitude()).csv_name,
        "order1.observe.paw3.acceleration.z.amplitude"
    );
    assert_eq!(find(3, ChannelId::FREQUENCY).csv_name, "f_hz");
    assert_eq!(find(3, acc.level()).csv_name, "paw3.z.level_db");
    assert_eq!(find(3, acc.level()).units, "dB");
    assert_eq!(
        find(3, ChannelId::point(p3, Quantity::Velocity, Dof::Y).rms()).csv_name,
        "paw3.y.vel_mm_s_rms"
    );
    assert_eq!(
        find(
            3,
            ChannelId::point(p3, Quantity::Displacement, Dof::X).phase()
        )
        .csv_name,
        "paw3.x.phase_deg"
    );
    assert_eq!(
        find(
            3,
            ChannelId::body(Quantity::Displacement, Dof::Rx).amplitude()
        )
        .csv_name,
        "body.rx.amp_rad"
    );
    assert_eq!(
        find(3, ChannelId::absorber_mass(a2, 0).amplitude()).csv_name,
        "A2.1.amp_m"
    );
    assert_eq!(
        find(3, ChannelId::support_force(s4, Dof::Z).amplitude()).csv_name,
        "paw4.z.force_n"
    );
    assert_eq!(
        find(3, ChannelId::foundation_force(Dof::Z).amplitude()).csv_name,
        "foundation.z.force_n"
    );
    assert_eq!(
        find(3, ChannelId::stroke(a2, 0).amplitude()).csv_name,
        "A2.1.stroke_m"
    );
    assert_eq!(
        find(
            4,
            ChannelId::body(Quantity::Displacement, Dof::Z).harmonic()
        )
        .csv_name,
        "body.z"
    );
    assert_eq!(
        find(4, ChannelId::absorber_mass(a2, 0).harmonic()).csv_name,
        "A2.1"
    );
    assert_eq!(
        find(4, ChannelId::support_force(s4, Dof::Z).harmonic()).csv_name,
        "paw4.z.force"
    );
    assert_eq!(
        find(4, ChannelId::stroke(a2, 0).harmonic()).csv_name,
        "A2.1.stroke"
    );
}

/// Combinations that are no channel, or indices not in the model, give `None`.
#[test]
fn ids_outside_the_table_are_no_channel() {
    let (_, model) = load("cases/paper_machine.toml");
    let none = [
        ChannelId::point(99, Quantity::Acceleration, Dof::X),
        ChannelId::point(0, Quantity::Acceleration, Dof::Rx),
        ChannelId::point(0, Quantity::Force, Dof::X),
        ChannelId::body(Quantity::Stroke, Dof::X),
        ChannelId::body(Quantity::Velocity, Dof::X).level(),
        ChannelId::stroke(0, 5),
        ChannelId::absorber_mass(99, 0),
        ChannelId::support_force(99, Dof::X),
        ChannelId::TIME.amplitude(),
        ChannelId::FREQUENCY.tracked(1),
        ChannelId::point(0, Quantity::Acceleration, Dof::X)
            .level()
            .tracked(1),
    ];
    for id in none {
        assert_eq!(id.channel(&model), None, "{id:?}");
    }
}
