//! The object store: same object same id, survives a restart, a crash in the
//! middle of an upload, concurrent uploads of one object, corrupted records.

use crate::util::object as object_common;
use graspd::force::Vec3;
use graspd::object::store::{ObjectStore, Source, StoreError, Upload};
use graspd::object::{Limits, MeshFormat, Units};
use object_common::*;
use std::sync::Arc;

fn upload(name: &str) -> Upload {
    let (v, f) = l_block();
    Upload {
        name: name.into(),
        source: Source::Mesh {
            format: MeshFormat::Stl,
            bytes: stl_binary(&v, &f),
        },
        units: Units::Mm,
        mass: Some(0.42),
        com: None,
        surface: Default::default(),
        crease_angle_deg: None,
    }
}

fn open(dir: &std::path::Path) -> ObjectStore {
    ObjectStore::open(dir, Limits::default(), 64 << 20).unwrap()
}

fn record_files(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir.join("objects"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn same_object_same_id_and_original_bytes_kept() {
    let dir = tempfile::tempdir().unwrap();
    let s = open(dir.path());
    let a = s.put(&upload("block")).unwrap();
    let b = s.put(&upload("block")).unwrap();
    assert!(a.created && !b.created);
    assert_eq!(a.object.id, b.object.id);
    assert_eq!(a.object.mass, Some(0.42));
    // Different parameters, different id.
    let mut heavier = upload("block");
    heavier.mass = Some(1.0);
    assert_ne!(s.put(&heavier).unwrap().object.id, a.object.id);
    assert_eq!(s.list().unwrap().len(), 2);
    let original = s.original(&a.object.id).unwrap();
    let Source::Mesh { bytes, .. } = upload("block").source else {
        unreachable!()
    };
    assert_eq!(original, vec![("upload.stl".to_string(), bytes)]);
}

#[test]
fn survives_a_restart() {
    let dir = tempfile::tempdir().unwrap();
    let id = {
        let s = open(dir.path());
        let mut u = upload("block");
        u.com = Some(Vec3::new(0.01, 0.02, 0.005));
        s.put(&u).unwrap().object.id.clone()
    };
    let s = open(dir.path());
    let listed = s.list().unwrap();
    assert_eq!(listed.len(), 1);
    assert_eq!(
        (
            listed[0].id.as_str(),
            listed[0].name.as_str(),
            listed[0].triangle_count
        ),
        (id.as_str(), "block", 20)
    );
    let o = s.get(&id).unwrap();
    assert_eq!((o.id.as_str(), o.mass), (id.as_str(), Some(0.42)));
    assert_eq!(o.com, Some(Vec3::new(0.01, 0.02, 0.005)));
    assert!((o.surface_area() - 0.0102).abs() < 1e-12);
    assert!(s.corrupted().is_empty());
}

#[test]
fn killed_mid_upload_leaves_nothing_half_listed() {
    let dir = tempfile::tempdir().unwrap();
    let good = open(dir.path())
        .put(&upload("block"))
        .unwrap()
        .object
        .id
        .clone();
    let objects = dir.path().join("objects");
    // A temp file a crashed writer left behind, and a record cut short (written in place by
    // something that did not use the temp-and-rename protocol).
    std::fs::write(
        objects.join(".tmp-999-0-0123456789abcdef0123456789abcdef"),
        b"GRASPD-OBJECT 1\n{\"id\":",
    )
    .unwrap();
    let full = std::fs::read(objects.join(format!("{good}.gobj"))).unwrap();
    let cut = "0123456789abcdef0123456789abcdef";
    std::fs::write(objects.join(format!("{cut}.gobj")), &full[..full.len() / 2]).unwrap();
    let s = open(dir.path());
    assert_eq!(
        s.list()
            .unwrap()
            .iter()
            .map(|m| m.id.clone())
            .collect::<Vec<_>>(),
        vec![good.clone()]
    );
    assert!(matches!(s.get(cut), Err(StoreError::Corrupted { .. })));
    let problems = s.corrupted();
    assert_eq!(problems.len(), 1);
    assert!(
        problems[0].1.contains("header names id")
            || problems[0].1.contains("cut short")
            || problems[0].1.contains("payload"),
        "{problems:?}"
    );
    // The temp file was swept; the partial record is kept for inspection but not served.
    assert!(
        !record_files(dir.path())
            .iter()
            .any(|f| f.starts_with(".tmp-"))
    );
    assert!(s.get(&good).is_ok());
}

#[test]
fn two_concurrent_uploads_of_one_object() {
    let dir = tempfile::tempdir().unwrap();
    let s = Arc::new(open(dir.path()));
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let s = s.clone();
            std::thread::spawn(move || s.put(&upload("block")).unwrap())
        })
        .collect();
    let puts: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(puts[0].object.id, puts[1].object.id);
    assert_eq!(puts.iter().filter(|p| p.created).count(), 1);
    assert_eq!(s.list().unwrap().len(), 1);
    assert_eq!(
        record_files(dir.path()),
        vec![format!("{}.gobj", puts[0].object.id)]
    );
    drop(s);
    let again = open(dir.path());
    assert_eq!(again.list().unwrap().len(), 1);
    assert!(again.get(&puts[0].object.id).is_ok());
}

#[test]
fn corrupted_record_is_reported_never_served() {
    let dir = tempfile::tempdir().unwrap();
    let id = open(dir.path())
        .put(&upload("block"))
        .unwrap()
        .object
        .id
        .clone();
    let path = dir.path().join("objects").join(format!("{id}.gobj"));
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 20;
    bytes[last] ^= 0x40; // one flipped bit in a vertex coordinate
    std::fs::write(&path, &bytes).unwrap();
    let s = open(dir.path());
    assert!(s.list().unwrap().is_empty());
    match s.get(&id) {
        Err(e @ StoreError::Corrupted { .. }) => {
            assert!(e.to_string().contains("hash mismatch"), "{e}")
        }
        other => panic!("{:?}", other.map(|o| o.id.clone())),
    }
    assert!(s.original(&id).is_err());
    // Deleting it and uploading again heals the store.
    assert!(s.delete(&id).unwrap());
    assert!(s.put(&upload("block")).unwrap().created);
    assert!(s.get(&id).is_ok());
}

#[test]
fn consistent_header_with_wrong_content_is_caught_by_the_content_id() {
    // Rewrite a record whose payload hash is right but whose mesh is not the id's.
    let dir = tempfile::tempdir().unwrap();
    let s = open(dir.path());
    let a = s.put(&upload("block")).unwrap().object.id.clone();
    let mut other = upload("block");
    other.units = Units::Cm;
    let b = s.put(&other).unwrap().object.id.clone();
    let objects = dir.path().join("objects");
    let mut record = std::fs::read(objects.join(format!("{b}.gobj"))).unwrap();
    let at = record
        .windows(b.len())
        .position(|w| w == b.as_bytes())
        .unwrap();
    record[at..at + a.len()].copy_from_slice(a.as_bytes());
    std::fs::write(objects.join(format!("{a}.gobj")), &record).unwrap();
    let s = open(dir.path());
    assert!(
        s.list().unwrap().iter().any(|m| m.id == a),
        "the header looks fine"
    );
    let e = s.get(&a).map(|o| o.id.clone()).unwrap_err();
    assert!(e.to_string().contains("content hash mismatch"), "{e}");
    assert!(
        !s.list().unwrap().iter().any(|m| m.id == a),
        "no longer listed once found out"
    );
}

#[test]
fn delete_and_not_found() {
    let dir = tempfile::tempdir().unwrap();
    let s = open(dir.path());
    let id = s.put(&upload("block")).unwrap().object.id.clone();
    assert!(s.delete(&id).unwrap());
    assert!(!s.delete(&id).unwrap());
    assert!(matches!(s.get(&id), Err(StoreError::NotFound { .. })));
    assert!(matches!(
        s.get("../../etc/passwd"),
        Err(StoreError::NotFound { .. })
    ));
    // The built-ins are the service's, not the store's.
    assert!(matches!(
        s.get("builtin:hex-nut"),
        Err(StoreError::NotFound { .. })
    ));
    assert!(open(dir.path()).list().unwrap().is_empty());
}

#[test]
fn cache_stays_under_its_byte_budget() {
    let dir = tempfile::tempdir().unwrap();
    let one = open(dir.path())
        .put(&upload("a"))
        .unwrap()
        .object
        .memory_bytes();
    let s = ObjectStore::open(dir.path(), Limits::default(), 2 * one + one / 2).unwrap();
    // Four objects: the masses differ (the name is not part of the id).
    let ids: Vec<String> = [0.1, 0.2, 0.3, 0.4]
        .iter()
        .map(|&m| {
            let mut u = upload("part");
            u.mass = Some(m);
            s.put(&u).unwrap().object.id.clone()
        })
        .collect();
    assert!(s.cached_bytes() <= 2 * one + one / 2);
    assert_eq!(s.cached_ids().len(), 2);
    // Evicted objects come back from disk.
    assert!(!s.cached_ids().contains(&ids[0]));
    assert_eq!(s.get(&ids[0]).unwrap().id, ids[0]);
    assert!(s.cached_ids().contains(&ids[0]));
}

#[test]
fn urdf_bundle_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let (v, f) = l_block();
    let urdf = r#"<robot name="r"><link name="a"><collision><geometry><mesh filename="package://r/block.obj" scale="0.001 0.001 0.001"/></geometry></collision></link></robot>"#;
    let files = [
        ("r.urdf".to_string(), urdf.as_bytes().to_vec()),
        ("r/block.obj".to_string(), obj(&v, &f)),
    ]
    .into_iter()
    .collect();
    let u = Upload {
        name: "r".into(),
        source: Source::Urdf {
            files,
            urdf_path: None,
        },
        units: Units::M,
        mass: Some(0.1),
        com: None,
        surface: Default::default(),
        crease_angle_deg: None,
    };
    let id = open(dir.path()).put(&u).unwrap().object.id.clone();
    let s = open(dir.path());
    let o = s.get(&id).unwrap();
    assert_eq!(o.report.triangle_count, 20);
    assert_eq!(s.original(&id).unwrap().len(), 2);
}

/// Two closed boxes (40 mm cubes) overlapping by 10 mm: a convex decomposition.
fn overlapping_boxes() -> Upload {
    let (v, f) = boxes(&[
        ([0.0; 3], [40.0; 3]),
        ([30.0, 0.0, 0.0], [70.0, 40.0, 40.0]),
    ]);
    Upload {
        name: "two boxes".into(),
        source: Source::Mesh {
            format: MeshFormat::Stl,
            bytes: stl_binary(&v, &f),
        },
        units: Units::Mm,
        mass: Some(0.3),
        com: None,
        surface: Default::default(),
        crease_angle_deg: None,
    }
}

/// A record stored before overlapping closed pieces were united (simulated by a store
/// that keeps every piece's faces, as the loader then did) still loads, under its id,
/// with the surface it was stored with, and says how to get the union.
#[test]
fn a_record_from_before_the_union_is_served_as_stored() {
    let dir = tempfile::tempdir().unwrap();
    let before = Limits {
        overlaps: graspd::object::Overlaps::Keep,
        ..Limits::default()
    };
    let (old_id, old_triangles) = {
        let s = ObjectStore::open(dir.path(), before, 64 << 20).unwrap();
        let put = s.put(&overlapping_boxes()).unwrap();
        (put.object.id.clone(), put.object.triangle_count())
    };
    assert_eq!(old_triangles, 24, "every face of both boxes");
    let s = open(dir.path());
    let o = s.get(&old_id).unwrap();
    assert_eq!((o.id.as_str(), o.triangle_count()), (old_id.as_str(), 24));
    assert!(s.corrupted().is_empty(), "{:?}", s.corrupted());
    let union = s.put(&overlapping_boxes()).unwrap();
    assert_ne!(union.object.id, old_id, "the union is another surface");
    let warning = o
        .report
        .warnings
        .iter()
        .find(|w| w.contains("stored before overlapping closed pieces were united"))
        .unwrap_or_else(|| panic!("{:?}", o.report.warnings));
    assert!(warning.contains(&union.object.id), "{warning}");
    // Both stay: nothing stored is lost.
    assert!(s.get(&old_id).is_ok() && s.get(&union.object.id).is_ok());
    assert_eq!(s.list().unwrap().len(), 2);
}

/// Two stores on one shared backend (`file://`, the object_store client's local
/// store, standing in for S3 between replicas).
fn shared_pair(dir: &std::path::Path) -> (ObjectStore, ObjectStore) {
    use graspd::object::blobs::Backend;
    use graspd::object::remote::Remote;
    let open = || {
        let remote = Remote::open(&format!("file://{}", dir.display())).unwrap();
        let backend = Arc::new(Backend::new(Box::new(remote), "file"));
        ObjectStore::open_in(&backend, Limits::default(), 64 << 20).unwrap()
    };
    (open(), open())
}

#[test]
fn replicas_on_a_shared_store_see_each_others_objects() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = shared_pair(dir.path());
    let put = a.put(&upload("shared")).unwrap();
    assert!(put.created);
    // B opened before A stored it: a miss is read through, and the listing re-reads.
    let got = b.get(&put.object.id).unwrap();
    assert_eq!(got.id, put.object.id);
    assert_eq!(got.triangle_count(), put.object.triangle_count());
    assert_eq!(b.meta(&put.object.id).unwrap().unwrap(), put.meta);
    assert_eq!(b.list().unwrap(), vec![put.meta.clone()]);
    // The same upload through B is not stored again: the first writer's header stays.
    let again = b.put(&upload("shared")).unwrap();
    assert!(!again.created);
    assert_eq!(again.meta, put.meta);
    // A delete through A leaves B's listing at its next read of the backend.
    assert!(a.delete(&put.object.id).unwrap());
    assert_eq!(b.list().unwrap(), vec![]);
    assert!(matches!(
        b.get(&put.object.id),
        Err(StoreError::NotFound { .. })
    ));
}

#[test]
fn racing_uploads_through_two_replicas_store_one_record() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = shared_pair(dir.path());
    let (ra, rb) = std::thread::scope(|s| {
        let ta = s.spawn(|| a.put(&upload("race")).unwrap());
        let tb = s.spawn(|| b.put(&upload("race")).unwrap());
        (ta.join().unwrap(), tb.join().unwrap())
    });
    assert_eq!(ra.object.id, rb.object.id);
    assert_eq!(
        u8::from(ra.created) + u8::from(rb.created),
        1,
        "exactly one writer creates it"
    );
    assert_eq!(record_files(dir.path()).len(), 1);
    assert_eq!(ra.meta, rb.meta, "both answer the stored header");
}

/// The name is metadata, not content (issue 27): the same geometry under another name is
/// the same object, answered with the name it was stored under; a record stored when
/// the name was part of the id still loads under that id.
#[test]
fn the_name_is_not_part_of_the_id_and_old_ids_still_load() {
    let dir = tempfile::tempdir().unwrap();
    let s = open(dir.path());
    let first = s.put(&upload("left block")).unwrap();
    let again = s.put(&upload("right block")).unwrap();
    assert!(first.created && !again.created);
    assert_eq!(again.object.id, first.object.id);
    assert_eq!(again.object.name, "left block", "the stored name stays");
    assert_eq!(s.get(&first.object.id).unwrap().name, "left block");
    assert_eq!(record_files(dir.path()).len(), 1);

    // The record as a store from before wrote it: under the id that hashed the name.
    let old_id = first.object.content_id_with_name();
    assert_ne!(old_id, first.object.id);
    drop(s);
    let objects = dir.path().join("objects");
    let record = std::fs::read(objects.join(format!("{}.gobj", first.object.id))).unwrap();
    let text = record
        .windows(first.object.id.len())
        .position(|w| w == first.object.id.as_bytes());
    let at = text.expect("the header holds the id");
    let mut old = record.clone();
    old[at..at + old_id.len()].copy_from_slice(old_id.as_bytes());
    std::fs::remove_file(objects.join(format!("{}.gobj", first.object.id))).unwrap();
    std::fs::write(objects.join(format!("{old_id}.gobj")), old).unwrap();
    for stale in std::fs::read_dir(dir.path()).unwrap() {
        let p = stale.unwrap().path();
        if p.is_file() {
            std::fs::remove_file(p).unwrap();
        }
    }
    let s = open(dir.path());
    let o = s.get(&old_id).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(
        (o.id.as_str(), o.name.as_str()),
        (old_id.as_str(), "left block")
    );
    assert!(s.corrupted().is_empty(), "{:?}", s.corrupted());
}
