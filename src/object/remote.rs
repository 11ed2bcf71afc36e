//! Records in an object store (`--store s3://bucket/prefix`, `gs://…`, `az://…`,
//! `file:///…`), through Apache Arrow's `object_store` client. Credentials and
//! endpoints come from the variables each cloud's tools read (`AWS_*`, `GOOGLE_*`,
//! `AZURE_*`). Content-addressed records are written with `PutMode::Create`, so two
//! replicas writing one record leave exactly one.

use super::blobs::{BlobError, Blobs, WriteMode};
use super::bridge::Bridge;
use object_store::path::Path as StorePath;
use object_store::{
    ObjectStore, ObjectStoreExt, ObjectStoreScheme, PutMode, PutOptions, PutPayload,
};
use std::sync::Arc;
use std::time::Duration;

/// Longest wait for one store call, retries included; past it the store counts as
/// unavailable and the request answers 503 with `Retry-After`.
const CALL_TIMEOUT: Duration = Duration::from_secs(10);

/// An object store under a prefix.
pub struct Remote {
    store: Arc<dyn ObjectStore>,
    prefix: StorePath,
    /// The URL as given, for messages (it carries no credentials: those are variables).
    url: String,
    bridge: Bridge,
}

/// Why `--store` could not be opened.
#[derive(Debug, thiserror::Error)]
#[error("--store {url}: {message}")]
pub struct OpenError {
    url: String,
    message: String,
}

impl Remote {
    /// Opens the store `url` names; nothing is read or written yet.
    pub fn open(url: &str) -> Result<Remote, OpenError> {
        let fail = |message: String| OpenError {
            url: url.to_owned(),
            message,
        };
        let parsed = url::Url::parse(url).map_err(|e| fail(e.to_string()))?;
        let (scheme, path) = ObjectStoreScheme::parse(&parsed).map_err(|e| fail(e.to_string()))?;
        let retry = object_store::RetryConfig {
            backoff: object_store::BackoffConfig {
                init_backoff: Duration::from_millis(100),
                max_backoff: Duration::from_secs(1),
                base: 2.0,
            },
            max_retries: 2,
            retry_timeout: Duration::from_secs(5),
        };
        let client = object_store::ClientOptions::new()
            .with_connect_timeout(Duration::from_secs(2))
            .with_timeout(Duration::from_secs(8));
        let built: Result<Arc<dyn ObjectStore>, object_store::Error> = match scheme {
            ObjectStoreScheme::Local => {
                let dir = parsed
                    .to_file_path()
                    .map_err(|()| fail("not a local path".into()))?;
                std::fs::create_dir_all(&dir).map_err(|e| fail(e.to_string()))?;
                object_store::local::LocalFileSystem::new_with_prefix(&dir)
                    .map(|s| Arc::new(s) as Arc<dyn ObjectStore>)
            }
            ObjectStoreScheme::AmazonS3 => {
                let allow_http = std::env::var("AWS_ALLOW_HTTP").is_ok_and(|v| v == "true");
                object_store::aws::AmazonS3Builder::from_env()
                    .with_url(url)
                    .with_retry(retry)
                    .with_client_options(client.with_allow_http(allow_http))
                    .build()
                    .map(|s| Arc::new(s) as Arc<dyn ObjectStore>)
            }
            ObjectStoreScheme::GoogleCloudStorage => {
                object_store::gcp::GoogleCloudStorageBuilder::from_env()
                    .with_url(url)
                    .with_retry(retry)
                    .with_client_options(client)
                    .build()
                    .map(|s| Arc::new(s) as Arc<dyn ObjectStore>)
            }
            ObjectStoreScheme::MicrosoftAzure => {
                object_store::azure::MicrosoftAzureBuilder::from_env()
                    .with_url(url)
                    .with_retry(retry)
                    .with_client_options(client)
                    .build()
                    .map(|s| Arc::new(s) as Arc<dyn ObjectStore>)
            }
            other => {
                return Err(fail(format!(
                    "{other:?} is not a store graspd takes; use s3://, gs://, az:// or file://"
                )));
            }
        };
        let store = built.map_err(|e| fail(e.to_string()))?;
        let prefix = match scheme {
            // The local store is rooted at the path itself.
            ObjectStoreScheme::Local => StorePath::default(),
            _ => StorePath::parse(path.as_ref()).map_err(|e| fail(e.to_string()))?,
        };
        let bridge = Bridge::new("graspd-store", 2).map_err(|e| fail(e.to_string()))?;
        Ok(Remote {
            store,
            prefix,
            url: url.trim_end_matches('/').to_owned(),
            bridge,
        })
    }

    /// The backend's label in metrics: the URL's scheme.
    pub fn kind(&self) -> &'static str {
        match self.url.split_once("://").map(|p| p.0) {
            Some("s3" | "s3a") => "s3",
            Some("gs") => "gs",
            Some("az" | "azure" | "abfs" | "abfss") => "az",
            Some("file") => "file",
            _ => "remote",
        }
    }

    fn path(&self, key: &str) -> StorePath {
        key.split('/')
            .filter(|p| !p.is_empty())
            .fold(self.prefix.clone(), |p, part| p.join(part))
    }

    fn unavailable(&self, e: impl std::fmt::Display) -> BlobError {
        BlobError::Unavailable {
            store: self.url.clone(),
            message: e.to_string(),
        }
    }

    /// Runs one store call on the bridge, with the call timeout.
    fn call<T: Send + 'static>(
        &self,
        fut: impl Future<Output = Result<T, object_store::Error>> + Send + 'static,
    ) -> Result<T, BlobError> {
        match self.bridge.run(CALL_TIMEOUT, fut) {
            Ok(r) => r.map_err(|e| self.unavailable(e)),
            Err(_) => Err(self.unavailable(format!("no answer within {CALL_TIMEOUT:?}"))),
        }
    }
}

/// Whether `path` is in `store` (a HEAD request).
async fn present(store: &dyn ObjectStore, path: &StorePath) -> Result<bool, object_store::Error> {
    match store.head(path).await {
        Ok(_) => Ok(true),
        Err(object_store::Error::NotFound { .. }) => Ok(false),
        Err(e) => Err(e),
    }
}

impl Blobs for Remote {
    fn names(&self, dir: &str) -> Result<Vec<String>, BlobError> {
        let store = self.store.clone();
        let prefix = self.path(dir);
        let listed = self.call(async move { store.list_with_delimiter(Some(&prefix)).await })?;
        Ok(listed
            .objects
            .into_iter()
            .filter_map(|o| o.location.filename().map(str::to_owned))
            .collect())
    }

    fn get(&self, key: &str) -> Result<Option<Vec<u8>>, BlobError> {
        let store = self.store.clone();
        let path = self.path(key);
        self.call(async move {
            match store.get(&path).await {
                Ok(r) => r.bytes().await.map(|b| Some(b.to_vec())),
                Err(object_store::Error::NotFound { .. }) => Ok(None),
                Err(e) => Err(e),
            }
        })
    }

    fn put(
        &self,
        key: &str,
        bytes: &[u8],
        mode: WriteMode,
        _durable: bool,
    ) -> Result<bool, BlobError> {
        let store = self.store.clone();
        let path = self.path(key);
        let payload = PutPayload::from(bytes.to_vec());
        let opts = PutOptions::from(match mode {
            WriteMode::Create => PutMode::Create,
            WriteMode::Overwrite => PutMode::Overwrite,
        });
        self.call(async move {
            match store.put_opts(&path, payload, opts).await {
                Ok(_) => Ok(true),
                Err(object_store::Error::AlreadyExists { .. }) => Ok(false),
                Err(e) => Err(e),
            }
        })
    }

    fn delete(&self, key: &str) -> Result<bool, BlobError> {
        let store = self.store.clone();
        let path = self.path(key);
        // S3 answers a delete of nothing with success: ask first.
        self.call(async move {
            match present(store.as_ref(), &path).await? {
                true => store.delete(&path).await.map(|()| true),
                false => Ok(false),
            }
        })
    }

    fn exists(&self, key: &str) -> Result<bool, BlobError> {
        let store = self.store.clone();
        let path = self.path(key);
        self.call(async move { present(store.as_ref(), &path).await })
    }

    fn ping(&self) -> Result<(), BlobError> {
        let store = self.store.clone();
        let prefix = self.prefix.clone();
        self.call(async move { store.list_with_delimiter(Some(&prefix)).await.map(|_| ()) })
    }

    fn locate(&self, key: &str) -> String {
        format!("{}/{key}", self.url)
    }

    fn shared(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_url_creates_once_and_lists() {
        let dir = tempfile::tempdir().unwrap();
        let url = format!("file://{}", dir.path().display());
        let r = Remote::open(&url).unwrap();
        assert_eq!(r.kind(), "file");
        assert!(
            r.put("objects/a.gobj", b"one", WriteMode::Create, true)
                .unwrap()
        );
        assert!(
            !r.put("objects/a.gobj", b"two", WriteMode::Create, true)
                .unwrap()
        );
        assert_eq!(r.get("objects/a.gobj").unwrap().unwrap(), b"one");
        assert_eq!(r.get("objects/b.gobj").unwrap(), None);
        assert_eq!(r.names("objects").unwrap(), vec!["a.gobj".to_owned()]);
        r.ping().unwrap();
        assert!(r.delete("objects/a.gobj").unwrap());
        assert!(!r.delete("objects/a.gobj").unwrap());
    }

    #[test]
    fn unknown_scheme_is_refused_with_the_url() {
        let e = Remote::open("ftp://host/x").err().unwrap().to_string();
        assert!(e.contains("ftp://host/x"), "{e}");
    }
}
