//! CDR as rosbag2 stores it: a 4-byte encapsulation header (`00 01 00 00` little-endian, `00 00 00 00`
//! big-endian), then the message's fields in order.

use byteorder::{BigEndian, LittleEndian};
use serde::{de::DeserializeOwned, Serialize};

/// Decodes a message; `Err` says what is wrong with the bytes.
pub fn decode<T: DeserializeOwned>(data: &[u8]) -> Result<T, String> {
    if data.len() < 4 {
        return Err(format!(
            "{} bytes: shorter than CDR's 4-byte header",
            data.len()
        ));
    }
    let body = &data[4..];
    let decoded = match data[1] {
        1 | 3 => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        0 | 2 => cdr_encoding::from_bytes::<T, BigEndian>(body),
        other => {
            return Err(format!(
                "encapsulation {:02x} {other:02x}: expected CDR (00 00 or 00 01)",
                data[0]
            ))
        }
    };
    decoded.map(|(v, _)| v).map_err(|e| e.to_string())
}

/// Encodes a message as little-endian CDR with its header.
pub fn encode<T: Serialize>(msg: &T) -> Vec<u8> {
    let mut out = vec![0, 1, 0, 0];
    out.extend(cdr_encoding::to_vec::<T, LittleEndian>(msg).expect("messages serialise"));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_ros::msgs::{Header, OccupancyGridUpdate};

    #[test]
    fn messages_round_trip_and_bad_bytes_are_named() {
        let msg = OccupancyGridUpdate {
            header: Header::now("map"),
            x: 3,
            y: -1,
            width: 2,
            height: 1,
            data: vec![0, 100],
        };
        let back: OccupancyGridUpdate = decode(&encode(&msg)).unwrap();
        assert_eq!((back.x, back.y, back.data), (3, -1, vec![0, 100]));
        assert!(decode::<OccupancyGridUpdate>(&[0, 1])
            .unwrap_err()
            .contains("shorter"));
        assert!(decode::<OccupancyGridUpdate>(&encode(&msg)[..20]).is_err());
        assert!(decode::<OccupancyGridUpdate>(&[0, 9, 0, 0, 1])
            .unwrap_err()
            .contains("encapsulation"));
    }
}
