//! Ethernet II → IPv4 → UDP, just enough to find the Velodyne payloads in a capture.

/// Why a captured frame carries no payload for us; the names are the summary's wording.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NotUdp {
    /// Shorter than its headers say (snap length, or a cut frame).
    Truncated,
    NotIpv4,
    NotUdp,
    /// A fragment of a larger datagram (Velodyne packets fit one frame; not reassembled).
    Fragment,
}

impl NotUdp {
    pub fn reason(self) -> &'static str {
        match self {
            NotUdp::Truncated => "truncated frames",
            NotUdp::NotIpv4 => "non-IPv4 frames",
            NotUdp::NotUdp => "non-UDP IPv4 packets",
            NotUdp::Fragment => "IP fragments",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Udp<'a> {
    pub source_port: u16,
    pub destination_port: u16,
    pub payload: &'a [u8],
}

const ETHERNET_HEADER: usize = 14;
const ETHERTYPE_IPV4: u16 = 0x0800;
const ETHERTYPE_VLAN: u16 = 0x8100;
const PROTOCOL_UDP: u8 = 17;
const UDP_HEADER: usize = 8;

fn be16(bytes: &[u8], at: usize) -> u16 {
    u16::from_be_bytes([bytes[at], bytes[at + 1]])
}

/// The UDP datagram inside an Ethernet frame (one 802.1Q VLAN tag is skipped).
pub fn udp_in_ethernet(frame: &[u8]) -> Result<Udp<'_>, NotUdp> {
    if frame.len() < ETHERNET_HEADER {
        return Err(NotUdp::Truncated);
    }
    let (mut ethertype, mut ip_at) = (be16(frame, 12), ETHERNET_HEADER);
    if ethertype == ETHERTYPE_VLAN {
        if frame.len() < ETHERNET_HEADER + 4 {
            return Err(NotUdp::Truncated);
        }
        (ethertype, ip_at) = (be16(frame, 16), ETHERNET_HEADER + 4);
    }
    if ethertype != ETHERTYPE_IPV4 {
        return Err(NotUdp::NotIpv4);
    }
    let ip = &frame[ip_at..];
    if ip.len() < 20 {
        return Err(NotUdp::Truncated);
    }
    let (version, header_len) = (ip[0] >> 4, (ip[0] & 0x0F) as usize * 4);
    if version != 4 || header_len < 20 {
        return Err(NotUdp::NotIpv4);
    }
    let total_len = be16(ip, 2) as usize;
    if total_len < header_len || ip.len() < header_len {
        return Err(NotUdp::Truncated);
    }
    let (more_fragments, fragment_offset) = (ip[6] & 0x20 != 0, be16(ip, 6) & 0x1FFF);
    if ip[9] != PROTOCOL_UDP {
        return Err(NotUdp::NotUdp);
    }
    if more_fragments || fragment_offset != 0 {
        return Err(NotUdp::Fragment);
    }
    // Ethernet pads short frames: the IP total length, not the frame, says where it ends.
    // But the VLP-16's position packets claim the data packets' total length (1234) in a
    // 554-byte frame: so a total length past the frame is not trusted, the UDP length is.
    let udp = &ip[header_len..total_len.min(ip.len())];
    if udp.len() < UDP_HEADER {
        return Err(NotUdp::Truncated);
    }
    let udp_len = be16(udp, 4) as usize;
    if udp_len < UDP_HEADER || udp.len() < udp_len {
        return Err(NotUdp::Truncated);
    }
    Ok(Udp {
        source_port: be16(udp, 0),
        destination_port: be16(udp, 2),
        payload: &udp[UDP_HEADER..udp_len],
    })
}

/// Builds frames (tests here and in the other modules).
#[cfg(test)]
pub mod build {
    /// An Ethernet II / IPv4 / UDP frame carrying `payload` to `port`.
    pub fn udp_frame(port: u16, payload: &[u8]) -> Vec<u8> {
        let mut f = vec![0xFF; 12];
        f.extend_from_slice(&0x0800u16.to_be_bytes());
        let total = (20 + 8 + payload.len()) as u16;
        f.extend_from_slice(&[0x45, 0]);
        f.extend_from_slice(&total.to_be_bytes());
        f.extend_from_slice(&[
            0, 0, 0x40, 0, 64, 17, 0, 0, 192, 168, 1, 201, 255, 255, 255, 255,
        ]);
        f.extend_from_slice(&2368u16.to_be_bytes());
        f.extend_from_slice(&port.to_be_bytes());
        f.extend_from_slice(&((8 + payload.len()) as u16).to_be_bytes());
        f.extend_from_slice(&[0, 0]);
        f.extend_from_slice(payload);
        f
    }
}

#[cfg(test)]
mod tests {
    use super::build::udp_frame;
    use super::*;

    #[test]
    fn finds_the_payload_and_ports() {
        let frame = udp_frame(2368, b"hello");
        let udp = udp_in_ethernet(&frame).unwrap();
        assert_eq!(
            (udp.source_port, udp.destination_port, udp.payload),
            (2368, 2368, &b"hello"[..])
        );

        // Ethernet padding after the datagram is not payload.
        let mut padded = frame.clone();
        padded.extend_from_slice(&[0; 20]);
        assert_eq!(udp_in_ethernet(&padded).unwrap().payload, b"hello");

        // A VLAN tag is skipped.
        let mut tagged = frame[..12].to_vec();
        tagged.extend_from_slice(&[0x81, 0x00, 0x00, 0x05]);
        tagged.extend_from_slice(&frame[12..]);
        assert_eq!(udp_in_ethernet(&tagged).unwrap().payload, b"hello");

        // An IP total length past the frame, with a UDP length that fits (VLP-16 position
        // packets): the UDP length wins.
        let mut overstated = frame.clone();
        overstated[16..18].copy_from_slice(&1234u16.to_be_bytes());
        assert_eq!(udp_in_ethernet(&overstated).unwrap().payload, b"hello");
    }

    #[test]
    fn other_frames_say_why() {
        let frame = udp_frame(2368, &[7; 100]);
        assert_eq!(udp_in_ethernet(&frame[..10]), Err(NotUdp::Truncated));
        assert_eq!(
            udp_in_ethernet(&frame[..frame.len() - 1]),
            Err(NotUdp::Truncated)
        );
        let mut ipv6 = frame.clone();
        ipv6[12..14].copy_from_slice(&[0x86, 0xDD]);
        assert_eq!(udp_in_ethernet(&ipv6), Err(NotUdp::NotIpv4));
        let mut tcp = frame.clone();
        tcp[14 + 9] = 6;
        assert_eq!(udp_in_ethernet(&tcp), Err(NotUdp::NotUdp));
        let mut fragment = frame.clone();
        fragment[14 + 6] = 0x20;
        assert_eq!(udp_in_ethernet(&fragment), Err(NotUdp::Fragment));
    }
}
