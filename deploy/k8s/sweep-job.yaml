# A Vermis sweep as a Kubernetes indexed Job: pod k (k = 0, 1, ...) runs
# shard k + 1 of VERMIS_SHARDS into /data/shards/k+1 on a shared volume;
# a failed shard is retried alone (backoffLimitPerIndex), and the others
# go on. Set the image, the scene and the arguments below, keep
# `completions`, `parallelism` and VERMIS_SHARDS equal, then
#
#   kubectl apply -f deploy/k8s/sweep-job.yaml
#   kubectl wait --for=condition=complete job/vermis-sweep
#
# and merge on the volume: vermis sweep-merge --out /data/merged /data/shards/*
# For an optimisation, run `vermis optimize` with `--restarts K` (K ≥ the
# shard count) and merge with `vermis optimize-merge`.
apiVersion: batch/v1
kind: Job
metadata:
  name: vermis-sweep
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2
  maxFailedIndexes: 16
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: your-registry/vermis:latest   # an image with the vermis command and scenes/
          env:
            - name: VERMIS_SCENE
              value: scenes/gait_n7_a4.ron
            - name: VERMIS_ARGS
              value: "--param worms[0].gait.amplitude=0.05:0.4:64 --param worms[0].load=10:30:16 --duration 6"
            - name: VERMIS_SHARDS
              value: "16"
          command: ["sh", "-c"]
          args:
            - >-
              set -f;
              exec vermis sweep "$VERMIS_SCENE" $VERMIS_ARGS
              --shard "$((JOB_COMPLETION_INDEX + 1))/$VERMIS_SHARDS"
              --out "/data/shards/$((JOB_COMPLETION_INDEX + 1))"
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: vermis-data
