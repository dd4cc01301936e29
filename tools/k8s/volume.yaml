# The shared volume for the shards and the merged dataset. Apply it once
# and on its own (kubectl apply -f tools/k8s/volume.yaml), so that deleting
# the Jobs (kubectl delete -k tools/k8s) never deletes the data.
#
# ReadWriteMany is required: the pods of the Indexed Job run on several
# nodes and all write to it at once (each into its own shard folder). A
# ReadWriteOnce volume would confine every pod to one node, or leave pods
# pending. The storage class must provide RWX with working file locks
# (rubsim locks each dataset folder): NFSv4, CephFS, or a cloud file
# service such as EFS or Filestore; set storageClassName to yours.
# Size: about 2.1 MB per recording of the default scenario, twice (shards
# and merged copy): 10 000 recordings need about 45 GB.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: rubsim-data
spec:
  accessModes: [ReadWriteMany]
  storageClassName: nfs # yours: kubectl get storageclass
  resources:
    requests:
      storage: 50Gi
