// placeholder until Algorithm 1 lands
