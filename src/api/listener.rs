//! A TCP listener with a bound on open connections.
//!
//! Every connection holds a permit of a semaphore of `max_connections`;
//! while all are taken the listener stops accepting, so further clients
//! wait in the kernel's backlog instead of each costing the process a task,
//! buffers and a parsed request. The permit is released when the
//! connection's stream is dropped.

use std::io;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};

use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// [`TcpListener`] that holds at most `max` connections open.
pub struct Limited {
    inner: TcpListener,
    open: Arc<Semaphore>,
}

impl Limited {
    /// Wraps `inner` with room for `max` connections.
    pub fn new(inner: TcpListener, max: usize) -> Self {
        Self {
            inner,
            open: Arc::new(Semaphore::new(max.max(1))),
        }
    }

    /// Connections that may still open now.
    pub fn free(&self) -> usize {
        self.open.available_permits()
    }
}

/// A connection and its permit.
pub struct Counted {
    stream: TcpStream,
    _permit: OwnedSemaphorePermit,
}

impl axum::serve::Listener for Limited {
    type Io = Counted;
    type Addr = std::net::SocketAddr;

    async fn accept(&mut self) -> (Self::Io, Self::Addr) {
        let permit = self
            .open
            .clone()
            .acquire_owned()
            .await
            .expect("the connection semaphore is never closed");
        loop {
            match self.inner.accept().await {
                Ok((stream, addr)) => {
                    // Small request/response pairs: no Nagle delay.
                    let _ = stream.set_nodelay(true);
                    return (
                        Counted {
                            stream,
                            _permit: permit,
                        },
                        addr,
                    );
                }
                // As axum's own listener: a failed accept (often too many
                // open files) is retried after a pause, never fatal.
                Err(e) => {
                    tracing::warn!("accept failed: {e}");
                    tokio::time::sleep(std::time::Duration::from_millis(50)).await;
                }
            }
        }
    }

    fn local_addr(&self) -> io::Result<Self::Addr> {
        self.inner.local_addr()
    }
}

impl AsyncRead for Counted {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_read(cx, buf)
    }
}

impl AsyncWrite for Counted {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.stream).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_shutdown(cx)
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        Pin::new(&mut self.stream).poll_write_vectored(cx, bufs)
    }

    fn is_write_vectored(&self) -> bool {
        self.stream.is_write_vectored()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::serve::Listener;

    #[tokio::test]
    async fn a_connection_past_the_bound_waits_until_one_closes() {
        let tcp = TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = tcp.local_addr().unwrap();
        let mut l = Limited::new(tcp, 1);
        assert_eq!(l.free(), 1);
        let _a = TcpStream::connect(addr).await.unwrap();
        let (first, _) = l.accept().await;
        assert_eq!(l.free(), 0);
        let _b = TcpStream::connect(addr).await.unwrap();
        let waiting = tokio::time::timeout(std::time::Duration::from_millis(200), l.accept()).await;
        assert!(waiting.is_err(), "accepted past the bound");
        drop(first);
        let second = tokio::time::timeout(std::time::Duration::from_secs(2), l.accept()).await;
        assert!(second.is_ok(), "not accepted after a connection closed");
    }

    #[tokio::test]
    async fn the_bound_is_what_was_asked_and_at_least_one() {
        let bind = || TcpListener::bind("127.0.0.1:0");
        assert_eq!(Limited::new(bind().await.unwrap(), 3).free(), 3);
        assert_eq!(Limited::new(bind().await.unwrap(), 0).free(), 1);
    }

    #[tokio::test]
    async fn a_counted_connection_carries_a_request_and_its_answer_both_ways() {
        let tcp = TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = tcp.local_addr().unwrap();
        // An echo of the request body: bytes must pass through poll_read
        // and back through the write half intact.
        let app = axum::Router::new().route("/echo", axum::routing::post(|b: String| async { b }));
        tokio::spawn(async move { axum::serve(Limited::new(tcp, 4), app).await });
        let body = "x".repeat(100_000);
        let sent = body.clone();
        let answer = tokio::task::spawn_blocking(move || {
            use std::io::{Read, Write};
            let mut c = std::net::TcpStream::connect(addr).unwrap();
            c.set_read_timeout(Some(std::time::Duration::from_secs(5)))
                .unwrap();
            let head = format!(
                "POST /echo HTTP/1.1\r\nHost: a\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                sent.len()
            );
            c.write_all(head.as_bytes()).unwrap();
            c.write_all(sent.as_bytes()).unwrap();
            let mut answer = String::new();
            c.read_to_string(&mut answer).unwrap();
            answer
        })
        .await
        .unwrap();
        assert!(
            answer.starts_with("HTTP/1.1 200"),
            "{}",
            &answer[..answer.len().min(80)]
        );
        assert!(answer.ends_with(&body), "the body did not come back whole");
    }
}
