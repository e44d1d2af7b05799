# A sweep as an Indexed Job: pod k runs shard k of 10
# (`connctl sweep --shards 10` reads JOB_COMPLETION_INDEX); then
# `connctl sweep-merge --out all.csv /out/shard-*.csv`.
apiVersion: batch/v1
kind: Job
metadata:
  name: connctl-sweep
spec:
  completionMode: Indexed
  completions: 10
  parallelism: 10
  backoffLimit: 3
  template:
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      containers:
        - name: sweep
          image: connctl:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              connctl sweep /scenarios/family.json --laws formation_displacement,lambda2_barrier,hybrid_links
              --seeds 1..1000 --shards 10 --out /out/shard-$JOB_COMPLETION_INDEX.csv
          resources:
            requests: {cpu: "1", memory: 512Mi}
            limits: {cpu: "2", memory: 1Gi}
          volumeMounts:
            - {name: scenarios, mountPath: /scenarios, readOnly: true}
            - {name: out, mountPath: /out}
      volumes:
        - name: scenarios
          configMap: {name: connctl-sweep-scenario}
        - name: out
          persistentVolumeClaim: {claimName: connctl-sweeps}
