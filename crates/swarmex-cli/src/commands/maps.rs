//! `swarmex maps`: look at a map file, and convert it between formats.

use crate::input::{bad, check_picture, load_map, ConfigArgs, LoadedMap, MapArgs};
use crate::output::{check_writable, write_atomic};
use anyhow::Result;
use std::path::{Path, PathBuf};
use swarmex_grid::{ascii, Grid};
use swarmex_maps::{encode, Format, Map};

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: MapsCommand,
}

#[derive(clap::Subcommand)]
enum MapsCommand {
    /// Print a map's size, cell counts and connected free regions, with a preview.
    Show(ShowArgs),
    /// Convert a map to another format (chosen by OUT's extension: .map, .yaml, .pgm, .png, .txt).
    Convert(ConvertArgs),
}

#[derive(clap::Args)]
struct ShowArgs {
    /// The map: a shipped map, a recipe (`maze?seed=3`) or a file (.map, .yaml, .pgm, .png, .txt).
    #[arg(value_name = "MAP")]
    map: String,
    #[command(flatten)]
    resample: MapArgs,
    #[command(flatten)]
    config: ConfigArgs,
    /// Print every cell as ASCII instead of a preview at most 100 characters wide.
    #[arg(long)]
    full: bool,
    /// Also draw the map into this PNG file (free white, obstacles black, unknown grey).
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Pixels per cell in the PNG [default: 1].
    #[arg(long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..=64))]
    cell_px: Option<u32>,
}

#[derive(clap::Args)]
struct ConvertArgs {
    /// The map to read.
    #[arg(value_name = "IN")]
    input: String,
    /// Where to write it; a ROS .yaml gets its .pgm image beside it.
    #[arg(value_name = "OUT")]
    output: PathBuf,
    #[command(flatten)]
    resample: MapArgs,
    #[command(flatten)]
    config: ConfigArgs,
}

pub fn run(args: Args) -> Result<()> {
    match args.command {
        MapsCommand::Show(a) => show(a),
        MapsCommand::Convert(a) => convert(a),
    }
}

fn load(name: &str, resample: &MapArgs, config: &ConfigArgs) -> Result<LoadedMap> {
    let mut config = config.load()?;
    config.map = name.to_string();
    resample.apply(&mut config, None)?;
    load_map(&config, Path::new(""))
}

fn percent(part: usize, whole: usize) -> f64 {
    100.0 * part as f64 / whole.max(1) as f64
}

fn show(args: ShowArgs) -> Result<()> {
    if let Some(path) = &args.png {
        check_writable(path)?;
    }
    let loaded = load(&args.map, &args.resample, &args.config)?;
    let map = &loaded.map;
    let (w, h) = (map.cells.width(), map.cells.height());
    if args.png.is_some() {
        check_picture(w, h, args.cell_px.unwrap_or(1))?;
    }
    let format = Format::from_extension(Path::new(&args.map))
        .map_or("shipped or generated map", Format::name);
    print!("{}: {format}, {w} x {h} cells", args.map);
    if let Some(r) = map.resolution {
        print!(
            ", {r} m per cell ({:.2} m x {:.2} m)",
            r * w as f64,
            r * h as f64
        );
    }
    if loaded.factor > 1 {
        print!(", downsampled {0} x {0}", loaded.factor);
    }
    println!();
    if let Some([x, y, yaw]) = map.origin {
        println!("origin: x {x} m, y {y} m, yaw {yaw} (of the lower-left cell)");
    }
    let c = map.counts();
    let all = w * h;
    println!(
        "cells: {} free ({:.1}%), {} obstacle ({:.1}%), {} unknown in the map ({:.1}%)",
        c.free,
        percent(c.free, all),
        c.obstacle,
        percent(c.obstacle, all),
        c.unknown,
        percent(c.unknown, all)
    );
    let components = map.components();
    let shown: Vec<String> = components.iter().take(5).map(|s| s.to_string()).collect();
    println!(
        "free regions (8-connected, no corner cutting): {}{}{}",
        components.len(),
        if components.is_empty() {
            ""
        } else {
            ", largest: "
        },
        shown.join(", ") + if components.len() > 5 { ", ..." } else { "" }
    );
    if args.full || w <= 100 {
        print!("{}", ascii::to_string(&map.cells));
    } else {
        let k = w.div_ceil(100);
        println!("preview, one character per {k} x {k} cells ('#' where any is an obstacle):");
        print!("{}", ascii::to_string(&map.downsample(k).cells));
    }
    if let Some(path) = &args.png {
        let px = args.cell_px.unwrap_or(1) as usize;
        write_atomic(path, &picture(map, px))?;
        println!("picture: {}", path.display());
    }
    Ok(())
}

/// The map as a grey PNG (map_saver's levels), each cell `px` pixels square.
fn picture(map: &Map, px: usize) -> Vec<u8> {
    let grey = swarmex_maps::ros::trinary_pixels(&map.cells);
    let (w, h) = (grey.width(), grey.height());
    let mut big = Grid::new(w * px, h * px, 0u8);
    for y in 0..h * px {
        for x in 0..w * px {
            big[y * w * px + x] = grey[(y / px) * w + x / px];
        }
    }
    swarmex_maps::png::write_grey(&big)
}

fn convert(args: ConvertArgs) -> Result<()> {
    let format = Format::from_extension(&args.output).ok_or_else(|| {
        bad(format!(
            "{}: cannot tell the format from the extension: expected .map, .yaml, .pgm, .png or .txt",
            args.output.display()
        ))
    })?;
    check_writable(&args.output)?;
    let loaded = load(&args.input, &args.resample, &args.config)?;
    let encoded = encode(&loaded.map, format, &args.output);
    // The image first, so that a YAML never names an image that is not there.
    if let Some((name, bytes)) = &encoded.image {
        let image = args.output.with_file_name(name);
        write_atomic(&image, bytes)?;
    }
    write_atomic(&args.output, &encoded.main)?;
    let (w, h) = (loaded.map.cells.width(), loaded.map.cells.height());
    let c = loaded.map.counts();
    println!(
        "wrote {} ({}, {w} x {h}: {} free, {} obstacle, {} unknown)",
        args.output.display(),
        format.name(),
        c.free,
        c.obstacle,
        c.unknown
    );
    if let Some((name, _)) = &encoded.image {
        println!("wrote {}", args.output.with_file_name(name).display());
    }
    if format == Format::MovingAi && c.unknown > 0 {
        println!(
            "note: MovingAI maps have no unknown cells: the {} unknown cells were written as obstacles (@)",
            c.unknown
        );
    }
    Ok(())
}
