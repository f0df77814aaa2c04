//! `std_msgs/Header`: `builtin_interfaces/Time stamp` (int32 sec, uint32 nanosec) and
//! `frame_id`. ROS 2 headers have no sequence number; ours travels only on our links.

use crate::cdr::{CdrError, Reader, Writer};
use schemas::Header;

const NS_PER_S: u64 = 1_000_000_000;

/// Why a message cannot be written as CDR.
#[derive(Clone, Debug, PartialEq)]
pub struct EncodeError(pub String);

impl std::fmt::Display for EncodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for EncodeError {}

/// (sec, nanosec) of a stamp; `builtin_interfaces/Time.sec` is an int32, so stamps from
/// 2038-01-19 on do not fit.
pub fn stamp(ns: u64) -> Result<(i32, u32), EncodeError> {
    let sec = i32::try_from(ns / NS_PER_S).map_err(|_| {
        EncodeError(format!(
            "header.stamp_ns {ns} is past 2038-01-19: builtin_interfaces/Time.sec is an int32"
        ))
    })?;
    Ok((sec, (ns % NS_PER_S) as u32))
}

pub fn write(w: &mut Writer, h: &Header) -> Result<(), EncodeError> {
    let (sec, nanosec) = stamp(h.stamp_ns)?;
    w.i32(sec);
    w.u32(nanosec);
    w.string(&h.frame_id);
    Ok(())
}

/// The header of a ROS message, with `seq` (which ROS 2 headers lack) given by the caller.
pub fn read(r: &mut Reader<'_>, seq: u64) -> Result<Header, CdrError> {
    let sec = r.i32("header.stamp.sec")?;
    let nanosec = r.u32("header.stamp.nanosec")?;
    if sec < 0 {
        return Err(r.error(format!(
            "header.stamp.sec is {sec}: stamps before 1970 have no stamp_ns"
        )));
    }
    if u64::from(nanosec) >= NS_PER_S {
        return Err(r.error(format!("header.stamp.nanosec is {nanosec}, not below 1e9")));
    }
    let frame_id = r.string("header.frame_id")?;
    Ok(Header {
        seq,
        stamp_ns: sec as u64 * NS_PER_S + u64::from(nanosec),
        frame_id,
    })
}
