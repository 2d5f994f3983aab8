from setuptools import find_packages, setup

package_name = 'ts_rosbag'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='ts-imitation maintainers',
    maintainer_email='maintainers@ts-imitation.invalid',
    description='rosbag2 MCAP reading and writing for the task-space selection workspace.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'bag_info = ts_rosbag.cli:info_main',
            'bag_reindex = ts_rosbag.cli:reindex_main',
        ],
    },
)
