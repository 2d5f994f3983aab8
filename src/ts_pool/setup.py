from glob import glob

from setuptools import find_packages, setup

package_name = 'ts_pool'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='Task-space pool (Table I maps, resampling, conflicts) and the pool node.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'pool = ts_pool.pool_node:main',
        ],
    },
)
