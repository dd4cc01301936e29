# A rubsim dataset on Kubernetes ≥ 1.29: an Indexed Job with one pod per
# shard, and a merge Job created suspended, to start once every shard is
# done. Every setting is here; steps in docs/datasets.md ("Kubernetes"):
#   kubectl apply -f tools/k8s/volume.yaml     # once: the shared volume
#   kubectl apply -k tools/k8s                 # the two Jobs
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - generate.yaml
  - merge.yaml
# The image built from the Dockerfile at the repository root and pushed
# where the cluster pulls from.
images:
  - name: rubsim
    newName: rubsim
    newTag: "0.1.0"
configMapGenerator:
  - name: rubsim-dataset
    literals:
      - SHARDS=16 # pods of the Indexed Job = shards; the only place it is set
      - COUNT=10000 # recordings in the dataset
      - SCENARIO=/opt/rubsim/scenarios/default.toml # in the image, or a file on the volume
      - OUT=/data/rubsim-data # merged dataset; shards in OUT-shards/shard-<i>
      - SPLIT_BY=build
      - SPLIT_RATIOS=0.7,0.15,0.15
# SHARDS also sets how many pods the Indexed Job runs (and at once: pods
# the cluster cannot place yet wait, pending).
replacements:
  - source:
      kind: ConfigMap
      name: rubsim-dataset
      fieldPath: data.SHARDS
    targets:
      - select:
          kind: Job
          name: rubsim-generate
        fieldPaths:
          - spec.completions
          - spec.parallelism
