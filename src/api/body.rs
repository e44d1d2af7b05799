//! A response body that keeps its request's share of the memory budget
//! until it has been sent.
//!
//! A 1500-node eigenvector answer is about 45 MB of JSON. Released when the
//! solve returns, its memory would be free in the budget while the bytes
//! still wait in the socket's queue, and the next admitted solves would
//! stack on top of it. The body yields the bytes in slices (no copies: each
//! slice shares the one buffer) and drops the [`Held`] share when the last
//! slice is out or the client goes away.

use std::pin::Pin;
use std::task::{Context, Poll};

use axum::body::Bytes;
use http_body::{Body, Frame, SizeHint};

use super::budget::Held;

/// Slices of this size let the connection write while the rest waits.
const SLICE: usize = 256 << 10;

/// The encoded answer and the memory it was counted for.
pub struct HeldBody {
    rest: Bytes,
    held: Option<Held>,
}

impl HeldBody {
    /// `bytes`, holding `held` until they are sent.
    pub fn new(bytes: Vec<u8>, held: Held) -> Self {
        Self {
            rest: Bytes::from(bytes),
            held: Some(held),
        }
    }
}

impl Body for HeldBody {
    type Data = Bytes;
    type Error = std::convert::Infallible;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        _cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, Self::Error>>> {
        if self.rest.is_empty() {
            self.held = None;
            return Poll::Ready(None);
        }
        let take = self.rest.len().min(SLICE);
        let slice = self.rest.split_to(take);
        Poll::Ready(Some(Ok(Frame::data(slice))))
    }

    fn is_end_stream(&self) -> bool {
        self.rest.is_empty()
    }

    fn size_hint(&self) -> SizeHint {
        SizeHint::with_exact(self.rest.len() as u64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::budget::SolveBudget;
    use crate::cost::Cost;
    use http_body_util::BodyExt;
    use std::time::Duration;

    #[tokio::test]
    async fn the_memory_share_is_released_when_the_answer_is_sent() {
        let budget = SolveBudget::new(1, 2, 100 << 20);
        let cost = Cost::memory(40.0 * (1 << 20) as f64);
        let answer = vec![b'7'; 3 * SLICE + 5];
        let (bytes, held) = budget
            .run(Duration::from_secs(5), cost, move |_| Ok(answer))
            .await
            .unwrap();
        let body = HeldBody::new(bytes, held);
        // The solve has returned; its answer still occupies its share.
        assert_eq!(budget.memory_free_mib(), 60);
        let mut body = std::pin::pin!(body);
        let first = body.frame().await.unwrap().unwrap().into_data().unwrap();
        assert_eq!(first.len(), SLICE);
        assert_eq!(budget.memory_free_mib(), 60);
        let mut rest = 0;
        while let Some(frame) = body.frame().await {
            rest += frame.unwrap().into_data().unwrap().len();
        }
        assert_eq!(rest, 2 * SLICE + 5);
        assert_eq!(budget.memory_free_mib(), 100);
    }

    #[tokio::test]
    async fn a_client_that_goes_away_releases_it_too() {
        let budget = SolveBudget::new(1, 2, 100 << 20);
        let cost = Cost::memory(30.0 * (1 << 20) as f64);
        let (bytes, held) = budget
            .run(Duration::from_secs(5), cost, |_| Ok(vec![0u8; 10]))
            .await
            .unwrap();
        let body = HeldBody::new(bytes, held);
        assert_eq!(budget.memory_free_mib(), 70);
        drop(body);
        assert_eq!(budget.memory_free_mib(), 100);
    }
}
