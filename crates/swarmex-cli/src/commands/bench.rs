//! `swarmex bench`: how fast the distance transform, the planner and a whole run are on this machine,
//! printed as tables (the workloads are in `swarmex_lab::bench`).

use crate::input::bad;
use anyhow::Result;
use std::time::Duration;
use swarmex_lab::bench::{self, GridKind};
use swarmex_sim::Kernel;

#[derive(clap::Args)]
pub struct Args {
    /// Which planner kernels to time: both side by side (with their ratio), or one.
    #[arg(long, value_parser = ["both", "two-label", "per-robot"], default_value = "both")]
    kernel: String,
    /// Team sizes of the planner benchmark, comma-separated.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        default_value = "1,4,16,64,256,1024"
    )]
    robots: Vec<usize>,
    /// Team size of the whole-run benchmark (0 to skip it).
    #[arg(long, value_name = "N", default_value_t = 64)]
    run_robots: usize,
    /// A short version: DT up to 1024 x 1024, the per-robot reference up to 64 robots, no whole run,
    /// fewer trials of the communication benchmark.
    #[arg(long)]
    quick: bool,
    /// Only the communication benchmark (own maps and links, SPEC 11).
    #[arg(long)]
    comm: bool,
    /// Run the large communication workload (256 robots, comm_range = 20) to its end as well.
    #[arg(long)]
    comm_whole: bool,
    /// Steps of the large communication workload's long stretch (256 robots, comm_range = 20), from
    /// the start (its first 50 steps are timed as well).
    #[arg(long, value_name = "N", default_value_t = 1000)]
    comm_steps: u64,
    /// Only the ROS coordinator: from a map message to every robot's goal, on large maps.
    #[arg(long)]
    ros: bool,
    /// Only robots as they are (SPEC 13): sensing's share of a step with a field of view and with
    /// lidar beams, and what footprints of one radius and of several cost the planner.
    #[arg(long)]
    sensors: bool,
    /// Only replaying: write a recording of this many minutes of a 4096 x 4112 map (a map every 5 s,
    /// TF at 10 Hz) and time `swarmex replay` on it.
    #[arg(long, value_name = "MINUTES")]
    replay: Option<u64>,
}

pub fn run(args: Args) -> Result<()> {
    if let Some(&n) = args.robots.iter().find(|&&n| n == 0 || n > 1 << 20) {
        return Err(bad(format!(
            "--robots {n}: expected team sizes from 1 to 1048576"
        )));
    }
    let (two, per) = match args.kernel.as_str() {
        "two-label" => (true, false),
        "per-robot" => (false, true),
        _ => (true, true),
    };
    println!("# swarmex bench\n");
    println!(
        "{} build, {} threads available; times are the fastest of several repetitions.\n",
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );

    if args.comm {
        return comm(args.quick, args.comm_steps, args.comm_whole);
    }
    if args.sensors {
        return sensors(args.quick);
    }
    if args.ros {
        ros(args.quick);
        return Ok(());
    }
    if let Some(minutes) = args.replay {
        return replay(minutes);
    }

    // 1. The DT alone.
    let sides: &[usize] = if args.quick {
        &[50, 256, 1024]
    } else {
        &[50, 256, 1024, 2048]
    };
    println!("## Distance transform: one source, the sweep alone (mask built once), ns per cell\n");
    print!("| grid |");
    for s in sides {
        print!(" {s}x{s} |");
    }
    println!("\n|---|{}", "---:|".repeat(sides.len()));
    for kind in GridKind::ALL {
        print!("| {} |", kind.name());
        for &side in sides {
            let grid = bench::bench_grid(kind, side);
            let t = bench::time_dt(&grid, 3, Duration::from_millis(300));
            print!(" {:.1} |", t.ns_per_cell());
        }
        println!();
    }

    // 2. One planning step of a team.
    let map = bench::den520d_x4();
    let cells = map.len();
    println!(
        "\n## Planner step: Tang-Jarvis on den520d upscaled 4x ({}x{}, {} cells), robots placed uniformly\n",
        map.width(),
        map.height(),
        cells
    );
    println!("| robots | two-label | per-robot | per-robot / two-label | peak memory (two-label) | steps/s (two-label) |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for &n in &args.robots {
        let reps = if n >= 256 { 2 } else { 5 };
        let fast = if two {
            memory::reset_peak();
            let (t, _) = bench::time_plan(&map, n, Kernel::TwoLabel, reps)
                .map_err(|e| bad(format!("{n} robots: {e}")))?;
            Some((t, memory::peak_mib()))
        } else {
            None
        };
        let slow = if per && (!args.quick || n <= 64) {
            let (t, _) = bench::time_plan(&map, n, Kernel::PerRobot, if n >= 64 { 1 } else { 3 })
                .map_err(|e| bad(format!("{n} robots: {e}")))?;
            Some(t)
        } else {
            None
        };
        let cells = [
            fast.map(|(t, _)| ms(t)),
            Some(slow.map_or("skipped".to_string(), ms)),
            fast.zip(slow)
                .map(|((f, _), s)| format!("{:.1}x", s.as_secs_f64() / f.as_secs_f64())),
            fast.map(|(_, peak)| peak.map_or("n/a".to_string(), |m| format!("{m:.0} MiB"))),
            fast.map(|(t, _)| format!("{:.1}", 1.0 / t.as_secs_f64())),
        ];
        let mut row = format!("| {n} |");
        for cell in cells {
            match cell {
                Some(text) => row.push_str(&format!(" {text} |")),
                None => row.push_str(" |"),
            }
        }
        println!("{row}");
    }

    // 3. Own maps and links.
    comm(args.quick, args.comm_steps, args.comm_whole)?;

    // 4. Robots as they are.
    println!();
    sensors(args.quick)?;

    // 5. A whole run.
    if !args.quick && args.run_robots > 0 {
        let n = args.run_robots;
        let (t, report) = bench::time_run(&map, n, Kernel::TwoLabel)
            .map_err(|e| bad(format!("{n} robots: {e}")))?;
        println!(
            "\n## Whole run: {n} robots on den520d upscaled 4x, two-label kernel\n\n{} after {} steps \
             in {:.1} s: {:.1} ms per step",
            if report.complete { "complete" } else { "INCOMPLETE" },
            report.steps,
            t.as_secs_f64(),
            1e3 * t.as_secs_f64() / report.steps.max(1) as f64
        );
    }
    Ok(())
}

/// The communication benchmark: on the paper's maps, a step of the same team with own maps against a
/// step of the shared map (all in one component; and at a short range, against the number of
/// components), then 256 robots on den520d upscaled 4x with `comm_range = 20`.
/// `swarmex ros` from a map message to goals: the message read into the planning map (map_server's
/// thresholds, obstacles grown by a 0.1 m radius), then every robot planned, on maps of about 4,000
/// cells a side at 0.05 m, their left half known.
fn ros(quick: bool) {
    let reps = if quick { 1 } else { 3 };
    println!(
        "## ROS coordinator: a map message to every robot's goal (Tang-Jarvis, robot_radius 0.1 m, the \
         map's left half known)\n"
    );
    println!("| map | cells | downsample | robots | read the message | plan | message to goals |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    let maps = [
        (
            "warehouse-10-20-10-2-1 upscaled 25x, 0.05 m",
            bench::warehouse(25),
        ),
        ("den520d upscaled 16x, 0.05 m", bench::den520d(16)),
    ];
    let config = swarmex_sim::Config::default();
    for (name, truth) in &maps {
        for (downsample, robots) in [(1, 3), (1, 16), (2, 3), (2, 16)] {
            let t =
                swarmex_ros::bench::map_to_goals(truth, 0.05, robots, downsample, &config, reps);
            println!(
                "| {name} | {}x{} | {downsample} | {robots} | {:.0} ms | {:.0} ms | {:.0} ms |",
                truth.width(),
                truth.height(),
                t.read.as_secs_f64() * 1e3,
                (t.total - t.read.min(t.total)).as_secs_f64() * 1e3,
                t.total.as_secs_f64() * 1e3,
            );
        }
    }
}

/// Robots as they are (SPEC 13) on den520d upscaled 4x with 64 robots: each sensor's share of the step,
/// and the planner's step with footprints (one radius for the team: one configuration space; two
/// radii: a Self-Map a robot on its own space).
fn sensors(quick: bool) -> Result<()> {
    let map = bench::den520d_x4();
    let (robots, steps) = (64, if quick { 20 } else { 100 });
    println!(
        "## Robots as they are: {robots} Tang-Jarvis robots on den520d upscaled 4x ({}x{}), the first \
         {steps} steps (target: sensing under a tenth of the step with sensor_beams = 360)\n",
        map.width(),
        map.height()
    );
    println!("| options | per step | planning | sensing | sensing's share |");
    println!("|---|---:|---:|---:|---:|");
    let cases: [(&str, &[&str]); 7] = [
        ("the paper's sensor (range 5)", &[]),
        ("sensor_fov = 90", &["sensor_fov=90"]),
        ("sensor_beams = 360", &["sensor_beams=360"]),
        (
            "sensor_beams = 360, range 20",
            &["sensor_beams=360", "sensor_range=20"],
        ),
        ("sensor_beams = 16", &["sensor_beams=16"]),
        ("radius 1, every robot", &["team=[{ radius = 1 }]"]),
        (
            "radius 1 for half, 0 for half",
            &["team=[{ count = 32, radius = 1 }, {}]"],
        ),
    ];
    for (name, pairs) in cases {
        let (t, taken) = bench::time_robots_as_they_are(&map, robots, pairs, steps)
            .map_err(|e| bad(format!("{name}: {e}")))?;
        let per = |d: Duration| d / taken as u32;
        println!(
            "| {name} | {} | {} | {} | {:.1}% |",
            ms(per(t.total())),
            ms(per(t.plan)),
            ms(per(t.sense)),
            100.0 * t.sense.as_secs_f64() / t.total().as_secs_f64().max(1e-12)
        );
    }
    Ok(())
}

/// `swarmex replay` on a long recording of a large map: writing it, then replaying it whole.
fn replay(minutes: u64) -> Result<()> {
    if minutes == 0 {
        return Err(bad("--replay 0: expected minutes, 1 or more"));
    }
    let truth = bench::den520d(16);
    let dir = std::env::temp_dir().join(format!("swarmex-bench-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let bag = dir.join("long.mcap");
    println!(
        "## Replaying {minutes} minutes of den520d upscaled 16x ({}x{}, 0.05 m): a map every 5 s, TF at 10 Hz, 3 robots\n",
        truth.width(),
        truth.height()
    );
    let t = std::time::Instant::now();
    let written = swarmex_bag::bench::write_long_recording(&bag, &truth, 0.05, minutes * 60, 5)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let write = t.elapsed();
    let t = std::time::Instant::now();
    let out = std::process::Command::new(std::env::current_exe()?)
        .args(["replay", &bag.display().to_string(), "--json"])
        .stdout(std::process::Stdio::null())
        .output()?;
    let replay = t.elapsed();
    let _ = std::fs::remove_dir_all(&dir);
    if !out.status.success() {
        return Err(anyhow::anyhow!(
            "replay failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    println!("| | maps | TF messages | bag | time | per map message |");
    println!("|---|---:|---:|---:|---:|---:|");
    let per = |d: Duration| d.as_secs_f64() * 1e3 / written.maps as f64;
    println!(
        "| write | {} | {} | {:.1} MB | {:.1} s | {:.0} ms |",
        written.maps,
        written.tf,
        written.bytes as f64 / 1e6,
        write.as_secs_f64(),
        per(write)
    );
    println!(
        "| replay (Tang-Jarvis, every map message) | | | | {:.1} s | {:.0} ms |",
        replay.as_secs_f64(),
        per(replay)
    );
    Ok(())
}

fn comm(quick: bool, large_steps: u64, whole: bool) -> Result<()> {
    use swarmex_sim::envs::PaperEnv;
    let trials = if quick { 3 } else { 20 };
    let robots = 8;
    println!(
        "\n## Own maps and links: {robots} Tang-Jarvis robots, {trials} trials to the end on each paper map\n"
    );
    println!(
        "A step with own maps against a shared-map step of the same team: one component (comm_range \
         = 1e9, target at most 1.5x), and comm_range = 5 (target at most the mean number of components \
         x).\n"
    );
    println!("| map | shared | one component | ratio | comm_range = 5 | ratio | components | ratio / components |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    for env in PaperEnv::ALL {
        let truth = env.shipped();
        let fail = |e| bad(format!("{env:?}: {e}"));
        let shared = bench::time_comm_study(&truth, robots, None, trials).map_err(fail)?;
        let one = bench::time_comm_study(&truth, robots, Some("1e9"), trials).map_err(fail)?;
        let short = bench::time_comm_study(&truth, robots, Some("5"), trials).map_err(fail)?;
        let ratio = |c: &bench::StepCost| c.per_step.as_secs_f64() / shared.per_step.as_secs_f64();
        println!(
            "| {} | {} | {} | {:.2}x | {} | {:.2}x | {:.2} | {:.2} |",
            env.name(),
            us(shared.per_step),
            us(one.per_step),
            ratio(&one),
            us(short.per_step),
            ratio(&short),
            short.groups,
            ratio(&short) / short.groups
        );
    }
    let map = bench::den520d_x4();
    let n = 256;
    let marks: Vec<u64> = match (quick, whole) {
        (true, _) => vec![10],
        (false, false) => vec![50, large_steps.max(50)],
        (false, true) => vec![50, large_steps.max(50), u64::MAX],
    };
    let mut marks = marks;
    marks.dedup();
    memory::reset_peak();
    let (stretches, report) = bench::time_comm_large(&map, n, "20", &marks)
        .map_err(|e| bad(format!("{n} robots: {e}")))?;
    println!(
        "\n{n} robots placed uniformly on den520d upscaled 4x ({}x{}), comm_range = 20, groups planned on \
         {} threads (target: at least 2 steps/s over every stretch, peak memory under 1 GiB)\n",
        map.width(),
        map.height(),
        bench::planning_threads(),
    );
    println!("| steps from the start | per step | steps/s | components on average |");
    println!("|---|---:|---:|---:|");
    for s in &stretches {
        let label = match s.ended {
            true => format!(
                "{} (the whole run, {})",
                s.steps,
                if report.complete {
                    "complete"
                } else {
                    "incomplete"
                }
            ),
            false => s.steps.to_string(),
        };
        println!(
            "| {label} | {} | {:.2} | {:.1} |",
            ms(s.elapsed / s.steps.max(1) as u32),
            s.steps_per_second(),
            s.groups
        );
    }
    println!(
        "\npeak memory {}",
        memory::peak_mib().map_or("n/a".to_string(), |m| format!("{m:.0} MiB"))
    );
    Ok(())
}

fn us(d: Duration) -> String {
    format!("{:.1} us", d.as_secs_f64() * 1e6)
}

fn ms(d: Duration) -> String {
    let ms = d.as_secs_f64() * 1e3;
    if ms >= 100.0 {
        format!("{ms:.0} ms")
    } else {
        format!("{ms:.2} ms")
    }
}

/// The process's peak resident memory, where the system tells it (Linux).
mod memory {
    /// Resets the peak to the current resident size (Linux: `5` into `/proc/self/clear_refs`).
    pub fn reset_peak() {
        let _ = std::fs::write("/proc/self/clear_refs", "5");
    }

    /// Returns the peak resident size since the last reset, in MiB (`VmHWM`), or `None` elsewhere.
    pub fn peak_mib() -> Option<f64> {
        let status = std::fs::read_to_string("/proc/self/status").ok()?;
        let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
        let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kib / 1024.0)
    }
}
