//! Every reader, fed arbitrary bytes and damaged copies of valid files, returns a map or an error and
//! never panics. `tests/corpus/` keeps hostile inputs (absurd sizes, truncated data, deep YAML nesting,
//! bytes that are not text) and every input that ever made a reader panic; each is replayed here. Add a
//! file there whenever the fuzzing finds a panic, before fixing it.

use proptest::prelude::*;
use std::path::Path;
use swarmex_maps::{parse, ros, Format, ReadOptions};

const FORMATS: [Format; 4] = [Format::MovingAi, Format::Pgm, Format::Png, Format::Ascii];

/// Small limits so that a fuzzed header cannot ask for much memory.
fn options() -> ReadOptions {
    ReadOptions {
        max_cells: 1 << 16,
        ..ReadOptions::default()
    }
}

/// Feeds `bytes` to every reader; any panic fails the test.
fn read_everything(bytes: &[u8]) {
    for format in FORMATS {
        let _ = parse(bytes, format, &options());
    }
    let _ = ros::parse_yaml(bytes, &options());
}

fn valid_files() -> Vec<Vec<u8>> {
    let real = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/real");
    let mut files: Vec<Vec<u8>> = ["maze-32-32-2.map", "lse_arena.pgm", "lse_arena.yaml"]
        .iter()
        .map(|f| std::fs::read(real.join(f)).unwrap())
        .collect();
    files.push(b"P2\n# c\n3 2\n15\n0 1 2\n3 4 15\n".to_vec());
    files.push(b"#..\n.?#\n".to_vec());
    let map = swarmex_maps::Map::new(swarmex_grid::Grid::new(5, 4, swarmex_maps::MapCell::Free));
    files.push(swarmex_maps::encode(&map, Format::Png, Path::new("x.png")).main);
    files
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000)
}

proptest! {
    // 2000 cases each by default; set PROPTEST_CASES for a longer hunt.
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        read_everything(&bytes);
    }

    #[test]
    fn damaged_files_never_panic(
        which in 0usize..6,
        cut in any::<prop::sample::Index>(),
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..8),
    ) {
        let mut bytes = valid_files().swap_remove(which);
        for (at, value) in flips {
            let i = at.index(bytes.len());
            bytes[i] = value;
        }
        let keep = cut.index(bytes.len() + 1);
        bytes.truncate(keep);
        read_everything(&bytes);
    }

    #[test]
    fn headers_with_any_numbers_never_panic(w in any::<u64>(), h in any::<u64>(), max in any::<u32>()) {
        read_everything(format!("type octile\nheight {h}\nwidth {w}\nmap\n...\n").as_bytes());
        read_everything(format!("P5\n{w} {h}\n{max}\n\0\0\0\0").as_bytes());
        read_everything(format!("P2\n{w} {h}\n{max}\n1 2 3\n").as_bytes());
    }
}

#[test]
fn the_corpus_reads_without_panicking() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        read_everything(&std::fs::read(&path).unwrap());
        count += 1;
    }
    assert!(count > 0, "the corpus in {} is not empty", dir.display());
}

/// A device that never ends (or a FIFO, or a pipe) is refused once it has given more bytes than a map
/// within the cell limit can take, whatever format its name says, and a regular file that large before
/// it is read.
#[cfg(unix)]
#[test]
fn endless_files_are_refused_at_the_byte_limit() {
    use swarmex_maps::{byte_limit, read, MapError};
    let dir = std::env::temp_dir().join(format!("swarmex-endless-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let options = options();
    for device in ["/dev/zero", "/dev/urandom"] {
        for name in ["m.map", "m.pgm", "m.png", "m.txt", "m.yaml", "m"] {
            let path = dir.join(name);
            let _ = std::fs::remove_file(&path);
            std::os::unix::fs::symlink(device, &path).unwrap();
            let format = Format::from_extension(&path);
            match read(&path, &options) {
                Err(MapError::TooLarge { limit, .. }) => {
                    assert_eq!(
                        limit,
                        byte_limit(format, options.max_cells),
                        "{device} as {name}"
                    )
                }
                other => panic!("{device} as {name}: {other:?}"),
            }
        }
    }
    let big = dir.join("big.txt");
    let limit = byte_limit(Some(Format::Ascii), options.max_cells);
    std::fs::File::create(&big)
        .unwrap()
        .set_len(limit + 1)
        .unwrap();
    assert!(matches!(
        read(&big, &options),
        Err(MapError::TooLarge { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
