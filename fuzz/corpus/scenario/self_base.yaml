base: input.yaml
