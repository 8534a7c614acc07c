//! [`Transport`] over UDP on a non-blocking socket. The only file that knows about sockets.

use std::io;
use std::net::{SocketAddr, UdpSocket};

use crate::transport::Transport;

/// A UDP socket and its peer. The peer is either given (the driver knows the robot) or
/// learnt from the first datagram received (the robot answers whoever said hello).
pub struct Udp {
    socket: UdpSocket,
    peer: Option<SocketAddr>,
}

impl Udp {
    /// Binds `local` (port 0: any free port) non-blocking, sending to `peer` if given.
    pub fn bind(local: SocketAddr, peer: Option<SocketAddr>) -> io::Result<Self> {
        let socket = UdpSocket::bind(local)?;
        socket.set_nonblocking(true)?;
        Ok(Self { socket, peer })
    }

    /// The local address (with the port chosen by the system).
    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }
}

impl Transport for Udp {
    fn send(&mut self, message: &[u8]) -> io::Result<()> {
        match self.peer {
            Some(peer) => match self.socket.send_to(message, peer) {
                Ok(_) => Ok(()),
                // the other side is gone: a lost packet, which the loops handle as such
                Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => Ok(()),
                Err(e) => Err(e),
            },
            None => Ok(()),
        }
    }

    fn try_recv(&mut self, buf: &mut [u8]) -> io::Result<Option<usize>> {
        loop {
            match self.socket.recv_from(buf) {
                Ok((len, from)) => {
                    self.peer.get_or_insert(from);
                    return Ok(Some(len));
                }
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => return Ok(None),
                // an ICMP "port unreachable" from an earlier send: skip it
                Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => continue,
                Err(e) => return Err(e),
            }
        }
    }
}
