//! `GET /v1/scenarios`, `GET /v1/scenarios/{key}` and `GET /v1/laws`: the
//! catalog of [`crate::app::catalog`] over HTTP.

use axum::extract::Path;
use axum::http::header;
use axum::response::IntoResponse;
use axum::Json;

use super::ApiError;
use crate::app::catalog;

/// `GET /v1/scenarios`: the shipped scenarios.
pub async fn scenarios() -> impl IntoResponse {
    Json(catalog::scenarios())
}

/// `GET /v1/scenarios/{key}`: one shipped scenario document, as shipped.
pub async fn scenario(Path(key): Path<String>) -> Result<impl IntoResponse, ApiError> {
    let json = catalog::scenario(&key).map_err(ApiError::NotFound)?;
    Ok(([(header::CONTENT_TYPE, "application/json")], json))
}

/// `GET /v1/laws`: every law with its defaults.
pub async fn laws() -> impl IntoResponse {
    Json(catalog::laws())
}
