use super::*;

#[test]
fn strategy_names_round_trip_through_serde_and_from_str() {
    for kind in StrategyKind::all() {
        let via_serde: StrategyKind = toml::Value::String(kind.name().into()).try_into().unwrap();
        assert_eq!(via_serde, kind);
        assert_eq!(kind.name().parse::<StrategyKind>(), Ok(kind));
    }
    let err = "frontier".parse::<StrategyKind>().unwrap_err();
    assert!(
        err.contains("\"frontier\"") && err.contains("potential-field"),
        "{err}"
    );
}

#[test]
fn keys_match_the_sections_in_order() {
    // Every optional key set, so that each appears in what a configuration writes.
    let mut full = Config::default().resolve(100, None).unwrap();
    full.reading = MapReading {
        cell_size: Some(0.5),
        occupied_thresh: Some(0.6),
        free_thresh: Some(0.2),
        negate: Some(true),
        ..full.reading
    };
    // The communication and failure keys are written only when they differ from their defaults.
    full.comm = crate::config::CommConfig {
        range: crate::Cells(5.0),
        line_of_sight: true,
        hops: crate::config::Hops::One,
        share_positions: crate::config::SharePositions::Global,
        record_ttl: crate::config::Limit::Finite(7),
        loss: 0.25,
        bandwidth: crate::config::Limit::Finite(30),
        base: Some(crate::config::BaseCell { x: 1, y: 2 }),
        end: crate::config::EndRule::BaseKnows,
    };
    full.failure = crate::config::FailureConfig {
        failures: "1@3".parse().unwrap(),
        failure_rate: 0.5,
        failure_detection: false,
    };
    // So are Explore-Bench's options.
    full.strategies.mmpf = MmpfConfig {
        cluster_distance: 4,
        attract: 2.0,
        revisit_penalty: 1.0,
        max_iterations: 10,
    };
    full.sensor.sensor_shape = SensorShape::Square;
    full.sensor.sensor_walls = crate::config::WallRule::Surface;
    // And SPEC 13's.
    full.sensor.sensor_fov = 90.0;
    full.sensor.sensor_beams = Some(16);
    full.sensor.beam_dropout = 0.1;
    full.sensor.scan_on_start = true;
    full.team = crate::config::Team(vec![
        crate::config::RobotKind {
            count: Some(1),
            speed: Some(2),
            ..Default::default()
        },
        crate::config::RobotKind::default(),
    ]);
    full.motion.motion = Connectivity::Four;
    full.motion.robots_share_cells = true;
    full.motion.paths = crate::config::PathRule::ExploreBench;
    full.schedule.stop_coverage = 0.98;
    full.schedule.coverage_cells = crate::config::CoverageCells::Mapped;
    full.schedule.check = true;
    full.schedule.step_seconds = Some(0.5);
    let json = serde_json::to_value(&full).unwrap();
    let names: Vec<&str> = json
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let mut sorted = keys();
    sorted.sort();
    assert_eq!(names, sorted, "serde_json writes a map's keys sorted");
    // The order a run's JSON shows them in is the declaration order, flat.
    let text = serde_json::to_string(&full).unwrap();
    let positions: Vec<usize> = keys()
        .iter()
        .map(|k| text.find(&format!("\"{k}\":")).unwrap())
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{text}");
    let table = toml::Table::try_from(&full).unwrap();
    assert_eq!(table.len(), keys().len());
}

#[test]
fn toml_layers_over_defaults() {
    let c = Config::from_toml("robots = 7\ncriterion = \"time\"\nstarts = [[1, 2]]\n").unwrap();
    assert_eq!(c.robots, 7);
    assert_eq!(c.tang_jarvis.criterion, Criterion::Time);
    assert_eq!(c.start.starts, vec![[1, 2]]);
    assert_eq!(c.motion.stay_cost, 0.3);
}

#[test]
fn toml_errors_name_the_line_and_key() {
    let e = Config::from_toml("robots = 3\nsensor_rang = 4\n")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("line 2: unknown key \"sensor_rang\""), "{e}");
    assert!(e.contains("(did you mean \"sensor_range\"?)"), "{e}");
    let mut c = Config::default();
    let e = c.set_pair("sensor_rnage=4").unwrap_err().to_string();
    assert!(
        e.starts_with(
            "unknown key \"sensor_rnage\" (did you mean \"sensor_range\"?); the keys are"
        ),
        "{e}"
    );
    let e = Config::from_toml("robots = 3\n\ncriterion = \"fast\"\n")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("line 3: criterion = \"fast\": unknown variant `fast`"),
        "{e}"
    );
    let e = Config::from_toml("sensor_range = \"far\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("line 1: sensor_range = \"far\""), "{e}");
    let e = Config::from_toml("robots = \n").unwrap_err().to_string();
    assert!(e.contains("line 1"), "a syntax error keeps its place: {e}");
}

#[test]
fn set_parses_toml_values_and_bare_words() {
    let mut c = Config::default();
    c.set_pair("sensor_range=7.5").unwrap();
    c.set_pair("criterion=time").unwrap();
    c.set_pair("line_of_sight=false").unwrap();
    c.set_pair("max_steps=100").unwrap();
    c.set_pair("starts=[[3,4],[5,6]]").unwrap();
    c.set_pair("map=maps/x.txt").unwrap();
    c.set_pair("pf_range=\"2m\"").unwrap();
    assert_eq!(c.sensor.range, Length::Cells(7.5));
    assert_eq!(c.tang_jarvis.criterion, Criterion::Time);
    assert!(!c.sensor.line_of_sight);
    assert_eq!(c.schedule.max_steps, Some(100));
    assert_eq!(c.start.starts, vec![[3, 4], [5, 6]]);
    assert_eq!(c.map, "maps/x.txt");
    assert_eq!(c.strategies.potential_field.range, Length::Metres(2.0));
    // Integers are accepted where floats are expected.
    c.set_pair("move_cost=2").unwrap();
    assert_eq!(c.motion.move_cost, 2.0);
}

#[test]
fn seeds_above_tomls_integers_are_read_from_their_digits() {
    // runs.csv writes any u64 seed; each must be usable again, by --set and in a file.
    let big = u64::MAX - 7;
    let mut c = Config::default();
    c.set_pair(&format!("seed={big}")).unwrap();
    c.set_pair(&format!("start_seed={big}")).unwrap();
    assert_eq!((c.seed, c.start_seed), (big, Some(big)));
    let file = Config::from_toml(&format!("seed = \"{big}\"\nstart_seed = 12")).unwrap();
    assert_eq!((file.seed, file.start_seed), (big, Some(12)));
    let e = c
        .set_pair("seed=18446744073709551616")
        .unwrap_err()
        .to_string();
    assert!(e.contains("up to 18446744073709551615"), "{e}");
    assert!(c.set_pair("seed=\"12a\"").is_err());
    assert!(c.set_pair("seed=-1").is_err());
}

#[test]
fn set_rejects_what_does_not_fit() {
    let mut c = Config::default();
    let before = c.clone();
    assert!(matches!(
        c.set_pair("robots"),
        Err(ConfigError::NotKeyValue(_))
    ));
    assert!(matches!(
        c.set_pair("robot=3"),
        Err(ConfigError::UnknownKey { .. })
    ));
    let e = c.set_pair("criterion=fast").unwrap_err().to_string();
    assert!(e.contains("criterion = fast"), "{e}");
    assert!(e.contains("energy"), "{e}");
    assert!(matches!(
        c.set_pair("robots=0"),
        Err(ConfigError::OutOfRange { .. })
    ));
    assert!(matches!(
        c.set_pair("robots=-2"),
        Err(ConfigError::BadValue { .. })
    ));
    assert!(matches!(
        c.set_pair("stay_cost=-1"),
        Err(ConfigError::OutOfRange { .. })
    ));
    assert!(matches!(
        c.set_pair("replan_every=0"),
        Err(ConfigError::OutOfRange { .. })
    ));
    assert_eq!(c, before, "a rejected override leaves the config unchanged");
}

#[test]
fn resolving_puts_every_length_in_cells_and_fills_the_limits() {
    let mut c = Config::default();
    c.set_pair("sensor_range=\"1m\"").unwrap();
    c.set_pair("cluster_radius=\"0.5m\"").unwrap();
    c.set_pair("seed=9").unwrap();
    let run = c.resolve(400, Some(0.25)).unwrap();
    assert_eq!(run.sensor.range, Cells(4.0));
    assert_eq!(run.start.cluster_radius, Cells(2.0));
    assert_eq!(run.strategies.potential_field.range, Cells(3.0));
    assert_eq!(
        (run.max_steps(), run.stall_steps(), run.start_seed()),
        (8000, 800, 9)
    );
    let e = c.resolve(400, None).unwrap_err().to_string();
    assert!(
        e.starts_with("sensor_range = 1m: expected a number of cells"),
        "{e}"
    );
    // A resolved configuration writes as the configuration it came from, lengths as numbers.
    let cells = Config::from_toml(&toml::to_string(&run).unwrap()).unwrap();
    assert_eq!(cells.sensor.range, Length::Cells(4.0));
}

#[test]
fn every_key_is_in_the_table_once() {
    let mut seen = std::collections::HashSet::new();
    for option in OPTIONS {
        assert!(seen.insert(option.key), "{} twice", option.key);
        assert!(!option.doc.is_empty(), "{} has no doc", option.key);
    }
}

#[test]
fn every_default_is_in_its_range_and_its_kind() {
    let defaults = Config::default();
    defaults.validate().unwrap();
    for option in OPTIONS {
        if let Some(value) = option.default_toml() {
            // The default reads back as itself.
            let mut c = Config::default();
            c.set_value(option.key, value.clone(), &value.to_string())
                .unwrap_or_else(|e| panic!("{}: {e}", option.key));
            assert_eq!(c, defaults, "{}", option.key);
        }
        if let Kind::Choice(names) = option.kind {
            let default = option.default_text();
            assert!(
                names().contains(&default.as_str()),
                "{}: {default}",
                option.key
            );
            for name in names() {
                let mut c = Config::default();
                if option.key == "end" {
                    c.set("base", "1,1").unwrap(); // "base-knows" needs a base
                }
                c.set(option.key, name)
                    .unwrap_or_else(|e| panic!("{} = {name}: {e}", option.key));
            }
        }
    }
}

#[test]
fn values_out_of_range_are_refused_with_the_range_in_words() {
    for option in OPTIONS {
        let Some(expected) = option.expected() else {
            continue;
        };
        let below = match option.range {
            Range::AtLeast(min) | Range::Above(min) => min - 1.0,
            Range::Between(min, _) => min as f64 - 1.0,
            Range::Closed(min, _) | Range::LeftOpen(min, _) | Range::RightOpen(min, _) => min - 0.5,
            Range::Any => unreachable!(),
        };
        if below < 0.0 && matches!(option.kind, Kind::Whole | Kind::Limit) {
            continue; // unsigned: refused by its type
        }
        let value = if matches!(option.kind, Kind::Whole | Kind::Limit) {
            format!("{}", below as i64)
        } else {
            format!("{below:?}")
        };
        let mut c = Config::default();
        let e = c.set(option.key, &value).unwrap_err().to_string();
        assert_eq!(
            e,
            format!("{} = {}: expected {expected}", option.key, below),
            "{}",
            option.key
        );
    }
}

#[test]
fn every_length_is_converted_by_resolve() {
    let lengths: Vec<&OptionSpec> = OPTIONS
        .iter()
        .filter(|o| matches!(o.kind, Kind::Length { .. }))
        .collect();
    assert_eq!(lengths.len(), 4);
    for option in lengths {
        let mut c = Config::default();
        c.set(option.key, "\"2m\"").unwrap();
        let run = c.resolve(100, Some(0.5)).unwrap();
        let written = serde_json::to_value(&run).unwrap();
        assert_eq!(written[option.key], 4.0, "{}", option.key);
        let e = c.resolve(100, None).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!("{} = 2m: expected a number of cells", option.key)),
            "{e}"
        );
    }
}

#[test]
fn keys_written_only_when_set_are_absent_from_a_default_configuration() {
    let written = toml::Table::try_from(Config::<Length>::default()).unwrap();
    for option in OPTIONS {
        let absent = matches!(
            option.default,
            DefaultIs::Absent(_) | DefaultIs::Resolved { .. }
        );
        assert_eq!(
            written.contains_key(option.key),
            option.written == Written::Always && !absent,
            "{}",
            option.key
        );
    }
}

#[test]
fn strategy_parameters_belong_to_strategies() {
    for option in OPTIONS {
        let users: Vec<&str> = option.strategies().iter().map(|s| s.name).collect();
        assert_eq!(
            option.group == Group::Strategy,
            !users.is_empty(),
            "{}: read by {users:?}",
            option.key
        );
    }
    for strategy in crate::strategy::STRATEGIES {
        for key in strategy.parameters {
            assert!(option(key).is_some(), "{}: no key {key}", strategy.name);
        }
    }
}

#[test]
fn spec_13s_sensor_options_refuse_what_they_cannot_do() {
    let refused = |pairs: &[&str]| -> String {
        let mut c = Config::default();
        for pair in pairs {
            if let Err(e) = c.set_pair(pair) {
                return e.to_string();
            }
        }
        c.resolve(100, None).unwrap_err().to_string()
    };
    for (pairs, message) in [
        (
            &["sensor_fov=0"][..],
            "sensor_fov = 0: expected a number of degrees in (0, 360]",
        ),
        (
            &["sensor_fov=400"],
            "sensor_fov = 400: expected a number of degrees in (0, 360]",
        ),
        (
            &["sensor_beams=0"],
            "sensor_beams = 0: expected a whole number from 1 to 1000000",
        ),
        (
            &["sensor_beams=8", "beam_dropout=1"],
            "beam_dropout = 1: expected a probability in [0, 1)",
        ),
        (
            &["beam_dropout=0.2"],
            "beam_dropout = 0.2: expected 0 without sensor_beams",
        ),
        (
            &["sensor_beams=8", "sensor_shape=\"square\""],
            "sensor_shape = \"square\": expected \"disc\" with sensor_beams = 8",
        ),
        (
            &["sensor_beams=8", "sensor_walls=\"surface\""],
            "sensor_walls = \"surface\": expected \"first\" with sensor_beams = 8",
        ),
        (
            &["sensor_fov=90", "sensor_shape=\"explore-bench\""],
            "sensor_shape = \"explore-bench\": expected \"disc\" or \"square\" with sensor_fov",
        ),
    ] {
        let e = refused(pairs);
        assert!(e.starts_with(message), "{pairs:?}: {e}");
    }
    let mut c = Config::default();
    for pair in [
        "sensor_fov=90",
        "sensor_beams=16",
        "beam_dropout=0.5",
        "scan_on_start=true",
    ] {
        c.set_pair(pair).unwrap();
    }
    let run = c.resolve(100, None).unwrap();
    assert_eq!(
        (run.sensor.sensor_fov, run.sensor.sensor_beams),
        (90.0, Some(16))
    );
}

#[test]
fn a_team_of_kinds_reads_fills_in_the_top_level_options_and_names_itself() {
    let c = Config::from_toml(
        "robots = 5\nsensor_range = 4\nmove_cost = 2\nteam = [{ name = \"scout\", count = 1, speed = 2, sensor_range = 8, radius = 1 }, { radius = 1, stay_cost = 0 }]\n",
    )
    .unwrap();
    let run = c.resolve(100, None).unwrap();
    let kinds = run.kinds();
    assert_eq!(kinds.len(), 2);
    let (scout, rest) = (&kinds[0], &kinds[1]);
    assert_eq!(
        (scout.name.as_str(), scout.count, scout.speed),
        ("scout", 1, 2)
    );
    assert_eq!(
        (scout.sensor_range, scout.radius, scout.move_cost),
        (8.0, 1.0, 2.0)
    );
    assert_eq!(
        (rest.name.as_str(), rest.count, rest.speed),
        ("kind 2", 4, 1)
    );
    assert_eq!(
        (rest.sensor_range, rest.radius, rest.stay_cost),
        (4.0, 1.0, 0.0)
    );
    assert_eq!(run.kind_of_robots(), vec![0, 1, 1, 1, 1]);
    assert_eq!(run.team.label(run.robots), "scout 1 + kind 2 4");
    // The default team is one kind of every robot, as the top-level options say.
    let plain = Config::default().resolve(100, None).unwrap();
    assert_eq!(plain.kinds().len(), 1);
    assert_eq!(plain.kinds()[0].count, 4);
    assert_eq!(plain.team.label(4), "");
    // A kind's range in metres is converted with the map's resolution.
    let mut m = Config::default();
    m.set_pair("team=[{ count = 4, sensor_range = \"2m\" }]")
        .unwrap();
    assert_eq!(
        m.resolve(100, Some(0.5)).unwrap().kinds()[0].sensor_range,
        4.0
    );
    assert!(m.resolve(100, None).is_err());
}

#[test]
fn a_team_that_does_not_add_up_or_has_a_bad_kind_is_refused() {
    let refused = |team: &str| -> String {
        let mut c = Config::default();
        match c.set_pair(&format!("team={team}")) {
            Err(e) => e.to_string(),
            Ok(()) => c.resolve(100, None).unwrap_err().to_string(),
        }
    };
    for (team, message) in [
        (
            "[{ count = 3 }]",
            "the kinds' counts add up to 3, but robots = 4",
        ),
        (
            "[{ count = 3 }, { count = 3 }]",
            "the kinds' counts add up to 6, but robots = 4",
        ),
        (
            "[{ count = 5 }, { speed = 2 }]",
            "the kinds' counts add up to 5, more than robots = 4",
        ),
        (
            "[{ speed = 2 }, { radius = 1 }]",
            "2 kinds leave their count out",
        ),
        (
            "[{ count = 4, speed = 0 }]",
            "kind 1: speed = 0: expected a whole number from 1 to 64",
        ),
        (
            "[{ name = \"wide\", radius = -1 }]",
            "wide (kind 1): radius = -1: expected a number of cells from 0 to 64",
        ),
        (
            "[{ sensor_fov = 0 }]",
            "sensor_fov = 0: expected a number of degrees in (0, 360]",
        ),
        (
            "[{ count = 0 }, {}]",
            "count = 0: expected a whole number from 1 up",
        ),
        (
            "[{ sensor_beams = 0 }]",
            "sensor_beams = 0: expected a whole number from 1 to 1000000",
        ),
        (
            "[{ move_cost = -1 }]",
            "move_cost = -1: expected a finite number >= 0",
        ),
    ] {
        let e = refused(team);
        assert!(
            e.starts_with("team = ") && e.contains(message),
            "{team}: {e}"
        );
    }
    let e = refused("[{ sped = 2 }]");
    assert!(
        e.contains("unknown field `sped`") && e.contains("speed"),
        "{e}"
    );
}
