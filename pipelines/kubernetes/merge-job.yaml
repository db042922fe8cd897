# Joins the shard stores of generate-job.yaml into /hints/eigen_full.h5 once that Job is
# complete (Kubernetes has no dependencies between Jobs: submit.sh waits for it). It refuses,
# naming them, when shards are missing or incomplete; exit 3 (some images failed, each listed in
# the store) counts as success.
apiVersion: batch/v1
kind: Job
metadata:
  name: depth-hints-merge
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.org/depth-hints:0.1.0
          command:
            - sh
            - -c
            - depth-hints merge --out /hints/eigen_full.h5; s=$?; [ $s -eq 3 ] && s=0; exit $s
          resources:
            requests: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: hints, mountPath: /hints}
      volumes:
        - name: hints
          persistentVolumeClaim: {claimName: depth-hints-out}
