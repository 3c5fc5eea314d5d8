//! `swarmex maps`: look at a map file, and convert it between formats.

use crate::input::{bad, check_picture, load_map, ConfigArgs, LoadedMap, MapArgs};
use crate::output::{check_writable, write_atomic};
use anyhow::Result;
use std::path::{Path, PathBuf};
use swarmex_grid::{ascii, Grid};
use swarmex_maps::{encode, Extent, Format, Map};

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
    /// Pixels per cell in the PNG [default: about 500 px on the longer side].
    #[arg(long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..=64))]
    cell_px: Option<u32>,
    /// Draw the whole canvas in the PNG, not only the part the map knows (with a margin of 2 cells).
    #[arg(long)]
    no_crop: bool,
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
    let extent = crop(map, args.no_crop);
    let px = args
        .cell_px
        .unwrap_or_else(|| swarmex_render::default_cell_px(extent.width, extent.height));
    if args.png.is_some() {
        check_picture(extent.width, extent.height, px)?;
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
        // The preview shows the part the map knows, as the picture does (unless --no-crop).
        let known = Map::new(within(&map.cells, extent));
        let k = extent.width.div_ceil(100);
        let part = match (extent.width, extent.height) == (w, h) {
            true => String::new(),
            false => format!(
                " of the known part, {} x {} cells from ({}, {})",
                extent.width, extent.height, extent.x, extent.y
            ),
        };
        println!(
            "preview{part}, one character per {k} x {k} cells ('#' where any is an obstacle):"
        );
        print!("{}", ascii::to_string(&known.downsample(k).cells));
    }
    if let Some(path) = &args.png {
        write_atomic(path, &picture(map, extent, px as usize))?;
        let whole = (extent.width, extent.height) == (w, h);
        println!(
            "picture: {} ({} x {} px{})",
            path.display(),
            extent.width * px as usize,
            extent.height * px as usize,
            if whole {
                String::new()
            } else {
                format!(
                    ", the known part: {} x {} cells from ({}, {})",
                    extent.width, extent.height, extent.x, extent.y
                )
            }
        );
    }
    Ok(())
}

/// The part of a map its pictures show: what it knows, with a margin of 2 cells, or all of it.
pub fn crop(map: &Map, whole: bool) -> Extent {
    if whole {
        Extent {
            x: 0,
            y: 0,
            width: map.cells.width(),
            height: map.cells.height(),
        }
    } else {
        map.extent(2)
    }
}

/// The `extent` of a map as a grey PNG (map_saver's levels), each cell `px` pixels square.
fn picture(map: &Map, extent: Extent, px: usize) -> Vec<u8> {
    let grey = swarmex_maps::ros::trinary_pixels(&map.cells);
    let w = grey.width();
    let (ew, eh) = (extent.width, extent.height);
    let mut big = Grid::new(ew * px, eh * px, 0u8);
    for y in 0..eh * px {
        for x in 0..ew * px {
            big[y * ew * px + x] = grey[(extent.y + y / px) * w + extent.x + x / px];
        }
    }
    swarmex_maps::png::write_grey(&big)
}

/// The format a map file is written in, by its extension; checks that it can be written.
pub fn output_format(path: &Path) -> Result<Format> {
    let format = Format::from_extension(path).ok_or_else(|| {
        bad(format!(
            "{}: cannot tell the format from the extension: expected .map, .yaml, .pgm, .png or .txt",
            path.display()
        ))
    })?;
    check_writable(path)?;
    Ok(format)
}

/// Writes a map file in `format`, a ROS YAML's image first, so that a YAML never names an image that
/// is not there. Returns the image's path, if the format has one.
pub fn write_map(map: &Map, format: Format, path: &Path) -> Result<Option<PathBuf>> {
    write_map_with_notes(map, format, path, &[])
}

/// Like [`write_map`], with `notes` as the file's leading comments where its format has them.
pub fn write_map_with_notes(
    map: &Map,
    format: Format,
    path: &Path,
    notes: &[String],
) -> Result<Option<PathBuf>> {
    let mut encoded = encode(map, format, path);
    swarmex_maps::add_notes(&mut encoded, format, notes);
    let image = match &encoded.image {
        Some((name, bytes)) => {
            let image = path.with_file_name(name);
            write_atomic(&image, bytes)?;
            Some(image)
        }
        None => None,
    };
    write_atomic(path, &encoded.main)?;
    Ok(image)
}

fn convert(args: ConvertArgs) -> Result<()> {
    let format = output_format(&args.output)?;
    let loaded = load(&args.input, &args.resample, &args.config)?;
    // The input's provenance goes with it, and a line saying where it came from.
    let input = Path::new(&args.input);
    // Only its head: the lines come first, and the map itself was read above.
    let head = |path: &Path| -> std::io::Result<Vec<u8>> {
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(
            &mut std::io::Read::take(std::fs::File::open(path)?, swarmex_maps::NOTES_BYTES),
            &mut bytes,
        )?;
        Ok(bytes)
    };
    let mut notes = match (input.is_file(), Format::from_extension(input)) {
        (true, Some(from)) => head(input)
            .map(|bytes| swarmex_maps::notes(&bytes, from))
            .unwrap_or_default(),
        _ => Vec::new(),
    };
    let provenance = notes.len();
    notes.push(format!(
        "converted from {} by swarmex maps convert",
        args.input
    ));
    let image = write_map_with_notes(&loaded.map, format, &args.output, &notes)?;
    if provenance > 0 && matches!(format, Format::MovingAi | Format::Png) {
        println!(
            "note: {} files hold no comments, so the input's {provenance} provenance lines are not carried over",
            format.name()
        );
    }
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
    if let Some(image) = image {
        println!("wrote {}", image.display());
    }
    if format == Format::MovingAi && c.unknown > 0 {
        println!(
            "note: MovingAI maps have no unknown cells: the {} unknown cells were written as obstacles (@)",
            c.unknown
        );
    }
    Ok(())
}

/// The cells of `grid` inside `extent`, as a grid of their own.
pub fn within<T: Clone>(grid: &Grid<T>, extent: Extent) -> Grid<T> {
    let cells = (extent.y..extent.y + extent.height)
        .flat_map(|y| (extent.x..extent.x + extent.width).map(move |x| (x, y)))
        .map(|(x, y)| grid[grid.index(x, y)].clone())
        .collect();
    Grid::from_vec(extent.width, extent.height, cells).expect("the extent lies within the grid")
}
