# An Indexed Job: pod K of N makes shard K of the split list into <out stem>.shard-K-of-N.h5
# beside --out (generate reads JOB_COMPLETION_INDEX; DEPTH_HINTS_SHARD_COUNT must equal
# `completions`). Apply it, wait for it to complete, then apply merge-job.yaml (submit.sh does
# both). Change the image, the volumes and the numbers marked below; the paths inside the
# container (/data, /hints) can stay.
apiVersion: batch/v1
kind: Job
metadata:
  name: depth-hints-generate
spec:
  completionMode: Indexed
  completions: 16          # shards; DEPTH_HINTS_SHARD_COUNT below must be the same
  parallelism: 16          # pods at once (fewer throttles the run)
  backoffLimit: 64         # restarts in all before the Job fails
  template:
    spec:
      # A pod that stops (eviction, node drain: SIGTERM, exit 75) or fails is restarted in
      # place and resumes from its shard's journal; a complete shard store is kept.
      restartPolicy: OnFailure
      terminationGracePeriodSeconds: 120   # the images in flight finish after SIGTERM
      containers:
        - name: generate
          image: registry.example.org/depth-hints:0.1.0   # an image with depth-hints on PATH
          command:
            - depth-hints
            - generate
            - --kitti-root
            - /data/kitti_raw
            - --split
            - /data/splits/eigen_full/all_files.txt
            - --out
            - /hints/eigen_full.h5
            - --threads
            - "8"
          env:
            - name: DEPTH_HINTS_SHARD_COUNT
              value: "16"
          resources:
            requests: {cpu: "8", memory: 2Gi}
            limits: {cpu: "8", memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data, readOnly: true}
            - {name: hints, mountPath: /hints}
      volumes:
        - name: data                 # the KITTI raw tree and the split lists
          persistentVolumeClaim: {claimName: kitti-raw, readOnly: true}
        - name: hints                # shared by every pod and the merge (ReadWriteMany)
          persistentVolumeClaim: {claimName: depth-hints-out}
