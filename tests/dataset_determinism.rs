//! The same dataset, byte for byte, whatever the thread count and however
//! the indices are sharded and merged.

use crate::dataset_support;

use dataset_support::{assert_same_dir, generate, manifest, run, scratch_dir, short_scenario};

const COUNT: u64 = 6;

#[test]
fn jobs_and_shards_give_identical_bytes() {
    let dir = scratch_dir("dataset_determinism");
    let scenario = short_scenario(&dir);
    let (one, two) = (dir.join("jobs1"), dir.join("jobs2"));
    generate(&scenario, &one, COUNT, &["--jobs", "1"]);
    generate(&scenario, &two, COUNT, &["--jobs", "2"]);
    assert_eq!(manifest(&one).len(), COUNT as usize);
    assert_same_dir(&one, &two);

    let shards = [dir.join("shard0"), dir.join("shard1")];
    for (k, shard) in shards.iter().enumerate() {
        generate(
            &scenario,
            shard,
            COUNT,
            &["--jobs", "2", "--shard", &format!("{k}/2")],
        );
        let indices: Vec<u64> = manifest(shard)
            .iter()
            .map(|r| r["index"].as_u64().unwrap())
            .collect();
        assert!(indices.iter().all(|i| i % 2 == k as u64), "{indices:?}");
        assert_eq!(indices.len(), COUNT as usize / 2);
    }
    let merged = dir.join("merged");
    let o = run(&[
        "merge".as_ref(),
        merged.as_os_str(),
        shards[0].as_os_str(),
        shards[1].as_os_str(),
    ]);
    assert!(o.status.success());
    assert_same_dir(&one, &merged);
    println!("jobs 1, jobs 2 and shards 0/2 + 1/2 merged: {COUNT} recordings, identical bytes");
}
